# Precompiled headers for the third-party and standard headers nearly every file parses
# (Eigen, nlohmann/json, GoogleTest, RapidCheck, the standard library): two precompiled
# headers for the whole tree, one for library code and one for tests, reused by every target.
# Parsing these headers was about half of each file's compile time. CUVTRACK_PCH=OFF builds
# without them (every file then compiles from its own includes only).

set(CUVTRACK_PCH_STANDARD
  <algorithm> <array> <bit> <cmath> <cstdint> <cstdlib> <filesystem> <fstream> <functional>
  <limits> <map> <memory> <numbers> <optional> <random> <set> <span> <sstream> <stdexcept>
  <string> <string_view> <utility> <vector>)

# The packages whose headers the precompiled headers hold, those of them this build has (a
# CUVTRACK_CORE_ONLY build has Eigen and GoogleTest only).
function(cuvtrack_pch_packages kind out)
  set(candidates Eigen3::Eigen nlohmann_json::nlohmann_json)
  if(kind STREQUAL "test")
    list(APPEND candidates GTest::gtest rapidcheck)
  endif()
  set(found)
  foreach(package IN LISTS candidates)
    if(TARGET ${package})
      list(APPEND found ${package})
    endif()
  endforeach()
  set(${out} ${found} PARENT_SCOPE)
endfunction()

# The headers of `packages`, for target_precompile_headers.
function(cuvtrack_pch_headers packages out)
  set(headers ${CUVTRACK_PCH_STANDARD} <Eigen/Core> <Eigen/Geometry>)
  if("nlohmann_json::nlohmann_json" IN_LIST packages)
    list(APPEND headers <nlohmann/json.hpp>)
  endif()
  if("GTest::gtest" IN_LIST packages)
    list(APPEND headers <gtest/gtest.h>)
  endif()
  if("rapidcheck" IN_LIST packages)
    list(APPEND headers <rapidcheck.h>)
  endif()
  set(${out} ${headers} PARENT_SCOPE)
endfunction()

# Builds the two anchors, each a tiny static library that owns one precompiled header.
function(cuvtrack_add_pch_anchors)
  set(anchor ${PROJECT_BINARY_DIR}/pch_anchor.cpp)
  file(WRITE ${anchor} "// Owns a precompiled header; no code.\n")
  foreach(kind library test)
    cuvtrack_pch_packages(${kind} packages)
    cuvtrack_pch_headers("${packages}" headers)
    add_library(cuvtrack_pch_${kind} STATIC ${anchor})
    target_link_libraries(cuvtrack_pch_${kind} PRIVATE ${packages} cuvtrack_warnings)
    target_precompile_headers(cuvtrack_pch_${kind} PRIVATE ${headers})
  endforeach()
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
    get_target_property(source_dir ${target} SOURCE_DIR)
    get_target_property(standard ${target} CXX_STANDARD)
    # Only our own C++20 targets: not GoogleTest built from source, not the C++17 ROS nodes.
    if(NOT type MATCHES "^(STATIC_LIBRARY|EXECUTABLE)$" OR target MATCHES "^(cuvtrack_pch_|fuzz_)"
       OR NOT source_dir MATCHES "^${PROJECT_SOURCE_DIR}" OR (standard AND NOT standard EQUAL 20))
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
    string(REPLACE "cuvtrack_pch_" "" kind ${anchor})
    cuvtrack_pch_packages(${kind} packages)
    foreach(package IN LISTS packages)
      target_include_directories(${target} SYSTEM PRIVATE $<TARGET_PROPERTY:${package},INTERFACE_INCLUDE_DIRECTORIES>)
    endforeach()
    target_precompile_headers(${target} REUSE_FROM ${anchor})
  endforeach()
endfunction()
