# SPDX-License-Identifier: Apache-2.0
# Transport benchmarks (run by tools/bench-transport.sh, not by ctest).
add_executable(fbsched_bench_transport_pingpong ${PROJECT_SOURCE_DIR}/tests/bench/transport_pingpong.cpp)
target_link_libraries(fbsched_bench_transport_pingpong PRIVATE fbsched::transport fbsched::warnings)
