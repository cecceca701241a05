# Test support shared by every test binary: bit comparisons, generated permutations and the
# RapidCheck case counts (one source, its counts set per binary).
add_library(cuvtrack_test_support INTERFACE)
target_include_directories(cuvtrack_test_support INTERFACE ${PROJECT_SOURCE_DIR})

# Gives `target` its default number of cases per property: `cases` in Release, `sanitized` under
# CUVTRACK_SANITIZE. RC_PARAMS="max_success=N" overrides both.
function(cuvtrack_rapidcheck_defaults target cases sanitized)
  set(source ${PROJECT_SOURCE_DIR}/testing/rapidcheck_defaults.cpp)
  target_sources(${target} PRIVATE ${source})
  set_property(SOURCE ${source} TARGET_DIRECTORY ${target} APPEND PROPERTY COMPILE_DEFINITIONS
               CUVTRACK_RC_CASES=${cases} CUVTRACK_RC_CASES_SANITIZED=${sanitized})
  set_property(SOURCE ${source} TARGET_DIRECTORY ${target} PROPERTY SKIP_PRECOMPILE_HEADERS ON)
  target_link_libraries(${target} PRIVATE cuvtrack_test_support)
endfunction()
