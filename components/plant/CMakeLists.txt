# SPDX-License-Identifier: Apache-2.0
add_executable(fbsched-plant main.cpp)
target_link_libraries(fbsched-plant PRIVATE fbsched::component fbsched::warnings)
