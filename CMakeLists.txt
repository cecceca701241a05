cmake_minimum_required(VERSION 3.22)
project(cuvtrack VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(CUVTRACK_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(CUVTRACK_BENCHMARKS "Build the Google Benchmark programs" ON)
option(CUVTRACK_FUZZERS "Build the libFuzzer targets (needs clang)" OFF)

# Eigen in config mode: CGAL's own FindEigen3 would otherwise hide Eigen3::Eigen.
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
find_package(GTest REQUIRED)
find_package(rapidcheck REQUIRED)
if(CUVTRACK_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Warnings for project code only; every target of ours links this.
add_library(cuvtrack_warnings INTERFACE)
target_compile_options(cuvtrack_warnings INTERFACE -Wall -Wextra -Wpedantic)

if(CUVTRACK_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

if(CUVTRACK_FUZZERS)
  # Coverage instrumentation for everything the fuzz targets link.
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

include(CTest)
enable_testing()
include(GoogleTest)

# Registers a GoogleTest executable with ctest under one label.
function(cuvtrack_add_test name label)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main cuvtrack_warnings)
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(core)
add_subdirectory(harness)
if(EXISTS ${PROJECT_SOURCE_DIR}/properties/CMakeLists.txt)
  add_subdirectory(properties)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/properties/protocol/CMakeLists.txt AND NOT TARGET protocol_properties)
  add_subdirectory(properties/protocol)
endif()
if(EXISTS ${PROJECT_SOURCE_DIR}/properties/phd/CMakeLists.txt AND NOT TARGET phd_properties)
  add_subdirectory(properties/phd)
endif()
add_subdirectory(properties/robot)
if(CUVTRACK_FUZZERS)
  add_subdirectory(fuzz)
endif()
