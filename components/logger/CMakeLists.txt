# SPDX-License-Identifier: Apache-2.0
add_executable(fbsched-logger main.cpp)
target_link_libraries(fbsched-logger PRIVATE fbsched::component fbsched::warnings)
