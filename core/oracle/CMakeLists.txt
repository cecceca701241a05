# Centralized oracles (team geometry, brute-force exchange sets, the scan diagram, the PHD plans): for the
# property suites, `--check-oracle`, tests and benchmarks only; no production path may call them.
add_library(cuvtrack_oracle
  phd_plans.cpp
  scan_diagram.cpp
  team_geometry.cpp
)
target_include_directories(cuvtrack_oracle PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_oracle
  PUBLIC cuvtrack_phd_agent cuvtrack_agent cuvtrack_geometry
  PRIVATE cuvtrack_warnings)

cuvtrack_add_test(oracle_test unit test/team_geometry_test.cpp)
target_link_libraries(oracle_test PRIVATE cuvtrack_oracle)

# The exact CUV oracle (CGAL's exact kernel with square roots). Not robot code, so not in the
# CUVTRACK_CORE_ONLY (aarch64) build. CGAL stays inside exact_cuv.cpp, which skips the
# precompiled header (CGAL sets -frounding-math, which the header was not built with).
if(NOT CUVTRACK_CORE_ONLY)
  add_library(cuvtrack_exact_oracle exact_cuv.cpp)
  target_include_directories(cuvtrack_exact_oracle PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
  target_link_libraries(cuvtrack_exact_oracle PUBLIC cuvtrack_geometry PRIVATE CGAL::CGAL CGAL::CGAL_Core cuvtrack_warnings)
  set_source_files_properties(exact_cuv.cpp PROPERTIES SKIP_PRECOMPILE_HEADERS ON)

  cuvtrack_add_test(exact_cuv_test unit test/exact_cuv_test.cpp)
  target_link_libraries(exact_cuv_test PRIVATE cuvtrack_exact_oracle)
endif()
