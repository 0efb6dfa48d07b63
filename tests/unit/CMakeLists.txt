# SPDX-License-Identifier: Apache-2.0
add_executable(fbsched_unit_tests
  lti_test.cpp
  pid_test.cpp
  pid_choices_test.cpp
  kernel_test.cpp
  policies_test.cpp
  classic_policies_test.cpp
  load_profile_test.cpp
  config_test.cpp
  limits_test.cpp
  model_test.cpp
  reproduction_test.cpp
  host_test.cpp
  plant_host_test.cpp
  trace_test.cpp
  sweep_test.cpp
  sweep_stats_test.cpp
  outputs_test.cpp
  verdict_test.cpp
  predictor_test.cpp
  acceptance_test.cpp)
target_link_libraries(fbsched_unit_tests PRIVATE fbsched::sim fbsched::report fbsched::config GTest::gtest_main fbsched::warnings)
target_compile_definitions(fbsched_unit_tests PRIVATE FBSCHED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fbsched_unit_tests
  PROPERTIES ENVIRONMENT "FBSCHED_DATA_DIR=${PROJECT_SOURCE_DIR}/data" LABELS unit)

# The checked-YAML reader and the files it serves (scenarios, QoS profiles), and the
# compiled-in Table 2. Run without FBSCHED_DATA_DIR: nothing here may need a data path.
set(_config_tests yaml_test.cpp)
if(TARGET fbsched_transport_core)
  list(APPEND _config_tests qos_yaml_test.cpp)
endif()
add_executable(fbsched_config_tests ${_config_tests})
target_link_libraries(fbsched_config_tests PRIVATE fbsched::config GTest::gtest_main fbsched::warnings)
if(TARGET fbsched_transport_core)
  target_link_libraries(fbsched_config_tests PRIVATE fbsched_transport_core)
endif()
target_compile_definitions(fbsched_config_tests PRIVATE FBSCHED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fbsched_config_tests TEST_PREFIX "config." PROPERTIES LABELS "unit;config")
