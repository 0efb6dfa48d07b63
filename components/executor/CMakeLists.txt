# SPDX-License-Identifier: Apache-2.0
add_executable(fbsched-executor main.cpp)
target_link_libraries(fbsched-executor PRIVATE fbsched::component fbsched::warnings)
