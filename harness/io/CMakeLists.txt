# What every part of the harness shares about talking to the outside: the one input-error
# type (exit 2 in `cuv`), the one way an input file is read (a regular file, with a bound), the
# one way an output file is written (complete or not at all) and the one reader of integers
# given as text (plain decimal).
add_library(cuvtrack_io STATIC decimal.cpp output_file.cpp input_file.cpp)
target_include_directories(cuvtrack_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(cuvtrack_io PRIVATE cuvtrack_warnings)

if(CUVTRACK_CORE_ONLY)
  return()  # the robot-side build needs the library only
endif()

cuvtrack_add_test(io_test unit test/decimal_test.cpp test/output_file_test.cpp test/input_file_test.cpp)
target_link_libraries(io_test PRIVATE cuvtrack_io)
