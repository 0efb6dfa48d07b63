# SPDX-License-Identifier: Apache-2.0
# The components as lifecycle nodes: executor, plant, scheduler, logger.
# Each process runs one of them on a NodeRuntime; a composed run runs all four.
add_library(fbsched_nodes
  src/policies.cpp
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
  PUBLIC fbsched::node fbsched::wire fbsched::sim fbsched::sched fbsched::config
  PRIVATE fbsched::fuzzy fbsched::report fbsched::warnings)
