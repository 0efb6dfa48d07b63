# SPDX-License-Identifier: Apache-2.0
# The node runtime: lifecycle nodes, the runtime that drives them, status,
# the clock seam and the pacers. Nothing below it knows about processes.
add_library(fbsched_node
  src/clock.cpp
  src/status.cpp
  src/node.cpp
  src/runtime.cpp
  src/realtime.cpp)
add_library(fbsched::node ALIAS fbsched_node)
target_include_directories(fbsched_node PUBLIC include)
target_link_libraries(fbsched_node PUBLIC fbsched::transport PRIVATE fbsched::warnings)
