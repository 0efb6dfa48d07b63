# SPDX-License-Identifier: Apache-2.0
# fbsched::yaml: the one checked-YAML reader (duplicate keys rejected, errors as
# file:line:col: key: message). No fbsched dependencies, so that every layer that
# reads a configuration file (scenarios here, deployments, QoS profiles in
# src/transport, run summaries) can use it. PIC: the transport core is linked
# into shared backends.
add_library(fbsched_yaml STATIC src/yaml.cpp)
add_library(fbsched::yaml ALIAS fbsched_yaml)
target_include_directories(fbsched_yaml PUBLIC include)
target_compile_features(fbsched_yaml PUBLIC cxx_std_20)
target_link_libraries(fbsched_yaml PRIVATE yaml-cpp fbsched::warnings)
set_target_properties(fbsched_yaml PROPERTIES POSITION_INDEPENDENT_CODE ON)

# fbsched::config: scenarios.
add_library(fbsched_config src/scenario.cpp)
add_library(fbsched::config ALIAS fbsched_config)
target_include_directories(fbsched_config PUBLIC include)
target_link_libraries(fbsched_config
  PUBLIC fbsched::yaml fbsched::core fbsched::kernel fbsched::sched
  PRIVATE fbsched::warnings)
