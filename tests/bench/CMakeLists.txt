# SPDX-License-Identifier: Apache-2.0
# Benchmarks: built with the tests, run by hand or by tools/bench.sh, never by ctest.
find_package(benchmark REQUIRED)
add_executable(bench_core bench_core.cpp)
target_link_libraries(bench_core PRIVATE fbsched::sim fbsched::config fbsched::nodes benchmark::benchmark fbsched::warnings)
target_compile_definitions(bench_core PRIVATE FBSCHED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
