# Precompiled headers for the third-party and standard headers nearly every file parses
# (Eigen, nlohmann/json, GoogleTest, RapidCheck, the standard library): two precompiled
# headers for the whole tree, one for library code and one for tests, reused by every target.
# Parsing these headers was about half of each file's compile time. CUVTRACK_PCH=OFF builds
# without them (every file then compiles from its own includes only).

set(CUVTRACK_PCH_STANDARD
  <algorithm> <array> <bit> <cmath> <cstdint> <cstdlib> <filesystem> <fstream> <functional>
  <limits> <map> <memory> <numbers> <optional> <random> <set> <span> <sstream> <stdexcept>
  <string> <string_view> <utility> <vector>)

# Builds the two anchors, each a tiny static library that owns one precompiled header.
function(cuvtrack_add_pch_anchors)
  set(anchor ${PROJECT_BINARY_DIR}/pch_anchor.cpp)
  file(WRITE ${anchor} "// Owns a precompiled header; no code.\n")
  add_library(cuvtrack_pch_library STATIC ${anchor})
  target_link_libraries(cuvtrack_pch_library PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json cuvtrack_warnings)
  target_precompile_headers(cuvtrack_pch_library PRIVATE ${CUVTRACK_PCH_STANDARD} <Eigen/Core> <Eigen/Geometry>
                            <nlohmann/json.hpp>)
  add_library(cuvtrack_pch_test STATIC ${anchor})
  target_link_libraries(cuvtrack_pch_test PRIVATE Eigen3::Eigen nlohmann_json::nlohmann_json GTest::gtest rapidcheck
                        cuvtrack_warnings)
  target_precompile_headers(cuvtrack_pch_test PRIVATE ${CUVTRACK_PCH_STANDARD} <Eigen/Core> <Eigen/Geometry>
                            <nlohmann/json.hpp> <gtest/gtest.h> <rapidcheck.h>)
endfunction()

# Every target defined in `dir` and below, depth first.
function(cuvtrack_targets_below dir out)
  get_property(targets DIRECTORY ${dir} PROPERTY BUILDSYSTEM_TARGETS)
  get_property(subdirs DIRECTORY ${dir} PROPERTY SUBDIRECTORIES)
  foreach(sub IN LISTS subdirs)
    cuvtrack_targets_below(${sub} below)
    list(APPEND targets ${below})
  endforeach()
  set(${out} ${targets} PARENT_SCOPE)
endfunction()

# Points every C++ library and program of the project at the matching precompiled header.
# Fuzz targets are left alone: their extra -fsanitize=fuzzer flag makes the header unusable.
function(cuvtrack_use_precompiled_headers)
  cuvtrack_targets_below(${PROJECT_SOURCE_DIR} targets)
  foreach(target IN LISTS targets)
    get_target_property(type ${target} TYPE)
    if(NOT type MATCHES "^(STATIC_LIBRARY|EXECUTABLE)$" OR target MATCHES "^(cuvtrack_pch_|fuzz_)")
      continue()
    endif()
    get_target_property(links ${target} LINK_LIBRARIES)
    if("GTest::gtest" IN_LIST links OR "rapidcheck" IN_LIST links)
      set(anchor cuvtrack_pch_test)
    else()
      set(anchor cuvtrack_pch_library)
    endif()
    # The anchor's headers must resolve for the target, whatever it links; include paths only,
    # so that nothing reaches the exported link interface of an installed library.
    set(packages Eigen3::Eigen nlohmann_json::nlohmann_json)
    if(anchor STREQUAL "cuvtrack_pch_test")
      list(APPEND packages GTest::gtest rapidcheck)
    endif()
    foreach(package IN LISTS packages)
      target_include_directories(${target} SYSTEM PRIVATE $<TARGET_PROPERTY:${package},INTERFACE_INCLUDE_DIRECTORIES>)
    endforeach()
    target_precompile_headers(${target} REUSE_FROM ${anchor})
  endforeach()
endfunction()
