# The float cells certified by the exact CUV oracle (CGAL; core/oracle/exact_cuv.h). A
# directory of its own: the RapidCheck case counts are set per directory on one shared source.
cuvtrack_add_test(exact_cuv_properties property exact_cuv_properties_test.cpp)
cuvtrack_rapidcheck_defaults(exact_cuv_properties 100 20)
target_link_libraries(exact_cuv_properties PRIVATE cuvtrack_property_support cuvtrack_exact_oracle rapidcheck_gtest)
