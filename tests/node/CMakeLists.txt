# SPDX-License-Identifier: Apache-2.0
# Node unit tests: the runtime, the in-process transport and the component
# nodes on a FakeClock. No DDS, no child processes; each test takes milliseconds.
if(NOT TARGET fbsched_nodes)
  return()
endif()
find_package(nlohmann_json 3 REQUIRED)  # reads summary.json in partial_outputs_test
add_executable(fbsched_node_tests
  inproc_test.cpp
  runtime_test.cpp
  composed_test.cpp
  piggyback_test.cpp
  scheduler_loss_test.cpp
  command_rejection_test.cpp
  handshake_test.cpp
  inline_test.cpp
  job_batches_test.cpp
  partial_outputs_test.cpp)
target_link_libraries(fbsched_node_tests PRIVATE
  fbsched::nodes fbsched::node fbsched::transport fbsched::wire fbsched::sim fbsched::report
  fbsched::config GTest::gtest_main fbsched::warnings nlohmann_json::nlohmann_json)
target_compile_definitions(fbsched_node_tests PRIVATE FBSCHED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fbsched_node_tests TEST_PREFIX "node."
  PROPERTIES ENVIRONMENT "FBSCHED_DATA_DIR=${PROJECT_SOURCE_DIR}/data" LABELS node)
