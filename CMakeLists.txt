# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.20)
project(fbsched VERSION 0.2.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(FBSCHED_WERROR "Treat warnings as errors" OFF)
option(FBSCHED_BUILD_TESTS "Build the test suite" ON)
option(FBSCHED_BUILD_BENCH "Build the benchmarks" ON)
# libFuzzer targets in tests/fuzz (clang only; the `sanitize` preset turns it on).
option(FBSCHED_FUZZ "Build the libFuzzer targets (needs clang and -fsanitize=fuzzer-no-link)" OFF)
if(FBSCHED_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "FBSCHED_FUZZ needs clang (libFuzzer); use the `sanitize` preset")
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

include(cmake/FbschedWarnings.cmake)

# Every executable lands in <build>/bin, so components find each other.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FUZZYLITE REQUIRED IMPORTED_TARGET fuzzylite)

# Shared data (fuzzy tables, designs) is found relative to the source tree, or
# FBSCHED_DATA_DIR at run time.
set(FBSCHED_SOURCE_DATA_DIR "${PROJECT_SOURCE_DIR}/data")

# fbsched/version.hpp (fbsched::version): the version, commit and vendors' versions.
include(cmake/FbschedVersion.cmake)

add_subdirectory(src)
add_subdirectory(components)

# The outside monitors of docs/topics.md ("Integrate with fbsched"), run by the
# observers.* tests.
option(FBSCHED_BUILD_EXAMPLES "Build the DDS monitor examples (examples/monitor)" ON)
if(FBSCHED_BUILD_EXAMPLES)
  add_subdirectory(examples/monitor)
endif()

fbsched_write_version_header()
# Every executable answers --version through fbsched::cli (components/common).

# The Python package (pybind11), when pybind11 is found.
option(FBSCHED_BUILD_PYTHON "Build the fbsched Python module (needs pybind11-dev, python3-dev)" ON)
if(FBSCHED_BUILD_PYTHON AND TARGET fbsched_policies)
  add_subdirectory(python)
endif()

# cmake --install, the fbsched CMake package and fbsched.pc.
include(cmake/FbschedInstall.cmake)

# cpack -G DEB: the fbsched and fbsched-dev Debian packages.
include(cmake/FbschedPackage.cmake)

if(FBSCHED_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
  # install.find_package and install.version (label install).
  add_subdirectory(tests/install)
endif()
