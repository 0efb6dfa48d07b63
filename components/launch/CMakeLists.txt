# SPDX-License-Identifier: Apache-2.0
add_executable(fbsched-launch main.cpp)
target_link_libraries(fbsched-launch PRIVATE fbsched::cli fbsched::launch fbsched::report
  fbsched::warnings)
