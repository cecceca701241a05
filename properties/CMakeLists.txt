# RapidCheck property suites (ctest label `property`). RC_PARAMS is honoured; see
# testing/rapidcheck_defaults.cpp for the default case count and how to replay a failure.

add_library(cuvtrack_property_support STATIC generators.cpp oracles.cpp)
target_include_directories(cuvtrack_property_support PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_property_support PUBLIC cuvtrack_geometry rapidcheck PRIVATE cuvtrack_warnings)

cuvtrack_add_test(geometry_properties property geometry_properties_test.cpp)
cuvtrack_rapidcheck_defaults(geometry_properties 300 100)
target_link_libraries(geometry_properties PRIVATE cuvtrack_property_support cuvtrack_oracle rapidcheck_gtest)
