# SPDX-License-Identifier: Apache-2.0
# An out-of-tree project built against an installed fbsched: the install test
# (tests/install/install_test.sh) configures it with CMAKE_PREFIX_PATH=<prefix>.
cmake_minimum_required(VERSION 3.20)
project(fbsched_consumer LANGUAGES CXX)

find_package(fbsched 0.2 CONFIG REQUIRED)

add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE fbsched::sim fbsched::transport fbsched::version)
