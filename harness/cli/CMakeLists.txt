# The `cuv` command-line tool. Subcommands live in a library so that tests can call them
# without a process; `cuv` itself is only main.cpp.
add_library(cuvtrack_cli STATIC
  cells_certify.cpp
  cells_command.cpp
  cells_input.cpp
  cells_output.cpp
  command.cpp
  explore_command.cpp
  explore_model.cpp
  json_input.cpp
  ospa_command.cpp
  recorded_command.cpp
  replay_command.cpp
  run_command.cpp
  sweep_command.cpp
  team_command.cpp
  svg_diagram.cpp
  trajectory_recorder.cpp
)
target_include_directories(cuvtrack_cli PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_cli
  PUBLIC cuvtrack_geometry cuvtrack_network cuvtrack_plot CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE PkgConfig::CAIRO cuvtrack_warnings)

target_link_libraries(cuvtrack_cli PUBLIC cuvtrack_metrics cuvtrack_sim cuvtrack_exact_oracle)

add_executable(cuv main.cpp)
target_link_libraries(cuv PRIVATE cuvtrack_cli cuvtrack_warnings)
target_compile_definitions(cuv PRIVATE CUVTRACK_VERSION="${PROJECT_VERSION}")

add_subdirectory(test)
