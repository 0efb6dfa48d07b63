# SPDX-License-Identifier: Apache-2.0
# The components as lifecycle nodes: executor, plant, scheduler, logger.
# Each process runs one of them on a NodeRuntime; a composed run runs all four.
# Every policy the build knows, plus plug-ins: no DDS, so that the Python module
# links it too.
add_library(fbsched_policies src/policies.cpp)
add_library(fbsched::policies ALIAS fbsched_policies)
target_include_directories(fbsched_policies PUBLIC include)
target_link_libraries(fbsched_policies
  PUBLIC fbsched::sched fbsched::config
  PRIVATE fbsched::fuzzy fbsched::plugin fbsched::warnings)

add_library(fbsched_nodes
  src/ports.cpp
  src/trace_publisher.cpp
  src/executor.cpp
  src/plant.cpp
  src/scheduler.cpp
  src/logger.cpp
  src/composed.cpp)
add_library(fbsched::nodes ALIAS fbsched_nodes)
target_include_directories(fbsched_nodes PUBLIC include)
target_link_libraries(fbsched_nodes
  PUBLIC fbsched::node fbsched::wire fbsched::sim fbsched::sched fbsched::config fbsched::policies
    fbsched::report
  PRIVATE fbsched::fuzzy fbsched::warnings)
