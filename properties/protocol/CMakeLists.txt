# Protocol properties (ctest label `property`): FindExgSet against the brute-force exchange set,
# and deadlock freedom of the shipped sequential exchange under exhaustive, random and PCT
# exploration. RC_PARAMS is honoured (testing/rapidcheck_defaults.cpp).
cuvtrack_add_test(protocol_properties property
  exchange_set_properties_test.cpp
  sequential_properties_test.cpp
  deadlock_properties_test.cpp
  protocol_generators.cpp
)
cuvtrack_rapidcheck_defaults(protocol_properties 100 25)
target_link_libraries(protocol_properties PRIVATE cuvtrack_network cuvtrack_property_support rapidcheck_gtest)
