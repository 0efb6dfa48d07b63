# SPDX-License-Identifier: Apache-2.0
add_library(fbsched_report src/table.cpp src/outputs.cpp src/summary_read.cpp)
add_library(fbsched::report ALIAS fbsched_report)
target_include_directories(fbsched_report PUBLIC include)
target_link_libraries(fbsched_report PUBLIC fbsched::sim PRIVATE fbsched::yaml fbsched::warnings)
