# SPDX-License-Identifier: Apache-2.0
add_executable(fbsched main.cpp fuzzy_table.cpp)
target_link_libraries(fbsched PRIVATE fbsched::component_args fbsched::report fbsched::sim fbsched::config
  fbsched::sched fbsched::fuzzy fbsched::warnings)
