# SPDX-License-Identifier: Apache-2.0
# Policy plug-ins (label unit, no DDS): the example of examples/policy-plugin
# built in tree, and plug-ins the loader must refuse.
add_library(fbsched_example_load_ratio MODULE ${PROJECT_SOURCE_DIR}/examples/policy-plugin/load_ratio.cpp)
target_link_libraries(fbsched_example_load_ratio PRIVATE fbsched::plugin_api fbsched::warnings)
set_target_properties(fbsched_example_load_ratio PROPERTIES CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)

set(_bad "")
foreach(variant 1 2 3 4 5)
  add_library(fbsched_bad_plugin_${variant} MODULE bad_plugin.cpp)
  target_link_libraries(fbsched_bad_plugin_${variant} PRIVATE fbsched::plugin_api fbsched::warnings)
  target_compile_definitions(fbsched_bad_plugin_${variant} PRIVATE BAD_PLUGIN=${variant})
  set_target_properties(fbsched_bad_plugin_${variant} PROPERTIES CXX_VISIBILITY_PRESET hidden)
  list(APPEND _bad "FBSCHED_BAD_PLUGIN_${variant}=\"$<TARGET_FILE:fbsched_bad_plugin_${variant}>\"")
endforeach()

add_executable(fbsched_plugin_tests plugin_test.cpp)
target_link_libraries(fbsched_plugin_tests PRIVATE fbsched::policies fbsched::plugin fbsched::sim fbsched::version
  GTest::gtest_main fbsched::warnings)
target_compile_definitions(fbsched_plugin_tests PRIVATE
  FBSCHED_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  FBSCHED_EXAMPLE_PLUGIN="$<TARGET_FILE:fbsched_example_load_ratio>" ${_bad})
add_dependencies(fbsched_plugin_tests fbsched_example_load_ratio fbsched_bad_plugin_1
  fbsched_bad_plugin_2 fbsched_bad_plugin_3 fbsched_bad_plugin_4 fbsched_bad_plugin_5)
gtest_discover_tests(fbsched_plugin_tests TEST_PREFIX "plugin."
  PROPERTIES ENVIRONMENT "FBSCHED_DATA_DIR=${PROJECT_SOURCE_DIR}/data" LABELS "unit;plugin")
