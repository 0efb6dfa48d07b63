add_executable(fbsched_unit_tests
  lti_test.cpp
  pid_test.cpp
  kernel_test.cpp
  policies_test.cpp
  config_test.cpp
  model_test.cpp
  reproduction_test.cpp
  host_test.cpp
  plant_host_test.cpp
  trace_test.cpp)
target_link_libraries(fbsched_unit_tests PRIVATE fbsched::sim fbsched::config GTest::gtest_main fbsched::warnings)
target_compile_definitions(fbsched_unit_tests PRIVATE FBSCHED_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(fbsched_unit_tests
  PROPERTIES ENVIRONMENT "FBSCHED_DATA_DIR=${PROJECT_SOURCE_DIR}/data" LABELS unit)
