# SPDX-License-Identifier: Apache-2.0
add_executable(fuzzy_tests
  design_test.cpp
  table_gen_test.cpp
  online_policy_test.cpp
  cli_test.cpp)
target_link_libraries(fuzzy_tests PRIVATE fbsched::fuzzy fbsched::fuzzy_table_cli fbsched::sched
  GTest::gtest_main
  fbsched::warnings)
target_compile_definitions(fuzzy_tests PRIVATE
  FBSCHED_FUZZY_FIXTURES="${CMAKE_CURRENT_SOURCE_DIR}/data")
gtest_discover_tests(fuzzy_tests
  PROPERTIES ENVIRONMENT "FBSCHED_DATA_DIR=${FBSCHED_SOURCE_DATA_DIR}")

# Benchmark of one scheduler decision; run by hand, never by ctest.
if(FBSCHED_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_executable(bench_fuzzy ${CMAKE_CURRENT_SOURCE_DIR}/../bench/fuzzy_bench.cpp)
  target_link_libraries(bench_fuzzy PRIVATE fbsched::fuzzy fbsched::sched benchmark::benchmark
    fbsched::warnings)
endif()

# The scenario comparison needs the in-process runner.
if(TARGET fbsched::sim)
  add_executable(fuzzy_scenario_tests paper_scenario_test.cpp)
  target_link_libraries(fuzzy_scenario_tests PRIVATE fbsched::fuzzy fbsched::sim fbsched::config
    GTest::gtest_main fbsched::warnings)
  target_compile_definitions(fuzzy_scenario_tests PRIVATE
    FBSCHED_PAPER_SCENARIO="${CMAKE_CURRENT_SOURCE_DIR}/../../deploy/scenarios/paper.yaml")
  gtest_discover_tests(fuzzy_scenario_tests
    PROPERTIES ENVIRONMENT "FBSCHED_DATA_DIR=${FBSCHED_SOURCE_DATA_DIR}")
endif()
