# Closed-loop trials and sweeps of the paper's experiments (Sec. 5): the world simulation
# around the agents, the scenario format of `cuv run` and `cuv sweep`.
add_library(cuvtrack_sim STATIC
  closed_loop.cpp
  loop_examined.cpp
  silence_oracle.cpp
  recorded_run.cpp
  scenario_team.cpp
  sim_scenario.cpp
  sweep.cpp
  sweep_merge.cpp
  paper_claims.cpp
  trial.cpp
  tracking_log.cpp
  world_models.cpp
)
target_include_directories(cuvtrack_sim PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_sim
  PUBLIC cuvtrack_network cuvtrack_robot cuvtrack_oracle cuvtrack_control cuvtrack_metrics cuvtrack_phd nlohmann_json::nlohmann_json
  PRIVATE cuvtrack_warnings Threads::Threads)
# The tool version is part of every sweep trial key (a new version never reuses old trials).
target_compile_definitions(cuvtrack_sim PRIVATE CUVTRACK_VERSION="${PROJECT_VERSION}")

cuvtrack_add_test(sim_test unit
  test/sim_scenario_test.cpp
  test/world_models_test.cpp
  test/trial_test.cpp
  test/closed_loop_test.cpp
  test/closed_loop_faults_test.cpp
  test/silent_peers_test.cpp
  test/loop_checks_test.cpp
  test/timer_choices_test.cpp
  test/network_faults_test.cpp
  test/sweep_test.cpp
  test/sweep_merge_test.cpp
  test/paper_claims_test.cpp
  test/tracking_log_test.cpp
)
target_link_libraries(sim_test PRIVATE cuvtrack_sim)
target_compile_definitions(sim_test PRIVATE CUVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

cuvtrack_add_test(commutation_test unit test/commutation_test.cpp)
target_link_libraries(commutation_test PRIVATE cuvtrack_sim)
target_compile_definitions(commutation_test PRIVATE CUVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
cuvtrack_add_test(state_sharing_test unit test/state_sharing_test.cpp)
target_link_libraries(state_sharing_test PRIVATE cuvtrack_sim)
target_compile_definitions(state_sharing_test PRIVATE CUVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

cuvtrack_add_test(sim_claims_test claims test/headline_claims_test.cpp)
target_link_libraries(sim_claims_test PRIVATE cuvtrack_sim)
target_compile_definitions(sim_claims_test PRIVATE CUVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

if(CUVTRACK_BENCHMARKS)
  add_executable(trial_bench bench/trial_bench.cpp)
  target_link_libraries(trial_bench PRIVATE cuvtrack_sim benchmark::benchmark cuvtrack_warnings)
  target_compile_definitions(trial_bench PRIVATE CUVTRACK_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
