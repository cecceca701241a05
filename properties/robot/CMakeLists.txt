# Whole-robot properties (ctest label `property`): generated closed loops against the in-loop
# oracles under random and PCT orders. RC_PARAMS is honoured (testing/rapidcheck_defaults.cpp).
cuvtrack_add_test(robot_properties property robot_properties_test.cpp)
cuvtrack_rapidcheck_defaults(robot_properties 200 60)
target_link_libraries(robot_properties PRIVATE cuvtrack_sim rapidcheck rapidcheck_gtest)
