# Centralized oracles (team geometry, brute-force exchange sets, the PHD plans): for the
# property suites, `--check-oracle`, tests and benchmarks only; no production path may call them.
add_library(cuvtrack_oracle
  phd_plans.cpp
  team_geometry.cpp
)
target_include_directories(cuvtrack_oracle PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_oracle
  PUBLIC cuvtrack_phd_agent cuvtrack_agent cuvtrack_geometry
  PRIVATE cuvtrack_warnings)

cuvtrack_add_test(oracle_test unit test/team_geometry_test.cpp)
target_link_libraries(oracle_test PRIVATE cuvtrack_oracle)
