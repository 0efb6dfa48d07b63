# SPDX-License-Identifier: Apache-2.0
# fbsched::launch: deployment parsing and the process supervisor behind fbsched-launch.
# Vendor-neutral on purpose: it starts processes and passes the vendor on, and links no DDS.
add_library(fbsched_launch src/deployment.cpp src/status.cpp src/supervisor.cpp
  src/network.cpp src/hang.cpp)
add_library(fbsched::launch ALIAS fbsched_launch)
target_include_directories(fbsched_launch PUBLIC include)
target_link_libraries(fbsched_launch PUBLIC fbsched::config PRIVATE fbsched::warnings)
# FBSCHED_LAUNCH_DEFAULT_VENDOR (the vendor of a process that no flag, environment
# or deployment names) is set by src/transport, where the build default is decided.
