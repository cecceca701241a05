# Cross build for the TurtleBot3's Raspberry Pi (aarch64) with Debian's g++-aarch64-linux-gnu;
# tests run under qemu-user. Used by the `aarch64` preset (CUVTRACK_CORE_ONLY: the robot side,
# core/, onboard/ and turtlebot3/ without ROS, and their unit tests; Eigen and nlohmann/json are
# header-only and GoogleTest is built from /usr/src/googletest).
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
# Same bits as on x86-64: GCC fuses a * b + c into one rounding (FMA) on aarch64 by default
# (-ffp-contract=fast), which changes results in the last bit (found by
# ExchangeSetTest.ExpandPolygonEqualsTheHullOfEveryDiscPoint). The agents promise bitwise
# determinism across platforms, so contraction is off.
set(CMAKE_C_FLAGS_INIT "-ffp-contract=off")
set(CMAKE_CXX_FLAGS_INIT "-ffp-contract=off")
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64 -L /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
# Eigen's CMake package is architecture-independent (headers only, /usr/include/eigen3).
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
