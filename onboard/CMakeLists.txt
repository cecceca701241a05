# What runs on a robot besides core: its configuration file (one per team) and the lines of
# its flight recording. The robot node links this and core only; the harness reads and writes
# the same formats through it.
add_library(cuvtrack_onboard
  recording_line.cpp
  team_file.cpp
  phd_params_json.cpp
  internal/json_fields.cpp)
target_include_directories(cuvtrack_onboard PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_onboard PUBLIC cuvtrack_robot nlohmann_json::nlohmann_json PRIVATE cuvtrack_warnings)

cuvtrack_add_test(onboard_test unit test/team_file_test.cpp test/recording_line_test.cpp)
target_link_libraries(onboard_test PRIVATE cuvtrack_onboard)
