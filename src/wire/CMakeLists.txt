# SPDX-License-Identifier: Apache-2.0
# The one mapping between simulation types and wire messages.
add_library(fbsched_wire src/wire.cpp)
add_library(fbsched::wire ALIAS fbsched_wire)
target_include_directories(fbsched_wire PUBLIC include)
target_link_libraries(fbsched_wire PUBLIC fbsched::msg fbsched::sim fbsched::sched PRIVATE fbsched::warnings)
