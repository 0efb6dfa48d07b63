# SPDX-License-Identifier: Apache-2.0
add_executable(fbsched-scheduler main.cpp)
target_link_libraries(fbsched-scheduler PRIVATE fbsched::component fbsched::warnings)
