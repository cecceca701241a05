# A project outside cuvtrack that uses its installed package: what CI builds to show that
# `cmake --install` gives a library others can link (ci/check-install).
cmake_minimum_required(VERSION 3.22)
project(cuvtrack_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(cuvtrack 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE cuvtrack::geometry cuvtrack::messages)
