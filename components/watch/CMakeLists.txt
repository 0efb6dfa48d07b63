# SPDX-License-Identifier: Apache-2.0
add_executable(fbsched-watch main.cpp)
target_link_libraries(fbsched-watch PRIVATE fbsched::component fbsched::warnings)
