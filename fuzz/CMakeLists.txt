# libFuzzer targets. Built only with CUVTRACK_FUZZERS=ON and clang (presets `asan` and `fuzz`); each is
# also a ctest test (label `fuzz`) that runs for a bounded time from the seed corpus here.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "CUVTRACK_FUZZERS needs clang (use the `asan` preset)")
endif()

set(CUVTRACK_FUZZ_SECONDS 12 CACHE STRING "Seconds each fuzz target runs under ctest")
# A fixed libFuzzer seed makes the CI pass reproducible; set 0 for a fresh random seed.
set(CUVTRACK_FUZZ_SEED 1 CACHE STRING "libFuzzer -seed for the ctest runs")

# Adds a fuzz target `name` from `source`, linked to `libraries`, with seed corpus `corpus`.
function(cuvtrack_add_fuzzer name source corpus)
  add_executable(${name} ${source})
  target_compile_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  target_link_libraries(${name} PRIVATE ${ARGN} cuvtrack_warnings)
  # New inputs go to the build tree; the shipped seeds are only read.
  set(work ${CMAKE_CURRENT_BINARY_DIR}/corpus/${corpus})
  add_test(NAME ${name}
           COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=1
                   sh -c "mkdir -p '${work}' && exec '$<TARGET_FILE:${name}>' -max_total_time=${CUVTRACK_FUZZ_SECONDS} -seed=${CUVTRACK_FUZZ_SEED} -timeout=10 -rss_limit_mb=2048 -print_final_stats=1 '${work}' '${CMAKE_CURRENT_SOURCE_DIR}/corpus/${corpus}'")
  set_tests_properties(${name} PROPERTIES LABELS fuzz TIMEOUT 300)
endfunction()

cuvtrack_add_fuzzer(fuzz_message_decode message_decode_fuzz.cpp message_decode cuvtrack_messages)
cuvtrack_add_fuzzer(fuzz_cells_input cells_input_fuzz.cpp cells_input cuvtrack_cli)
cuvtrack_add_fuzzer(fuzz_cuv_cell cuv_cell_fuzz.cpp cuv_cell cuvtrack_geometry)
cuvtrack_add_fuzzer(fuzz_scenario_parse scenario_parse_fuzz.cpp scenario_parse cuvtrack_network)
cuvtrack_add_fuzzer(fuzz_schedule schedule_fuzz.cpp schedule cuvtrack_network)
cuvtrack_add_fuzzer(fuzz_sim_scenario sim_scenario_fuzz.cpp sim_scenario cuvtrack_sim)
