# SPDX-License-Identifier: Apache-2.0
# fuzzy-table's command line, shared by `fbsched fuzzy-table` and fbsched-fuzzy-table.
add_library(fbsched_fuzzy_table_cli fuzzy_table.cpp)
add_library(fbsched::fuzzy_table_cli ALIAS fbsched_fuzzy_table_cli)
target_include_directories(fbsched_fuzzy_table_cli PUBLIC include)
target_link_libraries(fbsched_fuzzy_table_cli PUBLIC fbsched::cli PRIVATE fbsched::fuzzy
  fbsched::warnings)

add_executable(fbsched main.cpp security_cli.cpp)
target_link_libraries(fbsched PRIVATE fbsched::cli fbsched::fuzzy_table_cli fbsched::nodes
  fbsched::security fbsched::launch
  fbsched::report fbsched::sim fbsched::config fbsched::sched fbsched::fuzzy fbsched::warnings)
