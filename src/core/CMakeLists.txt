# SPDX-License-Identifier: Apache-2.0
add_library(fbsched_core
  src/lti.cpp
  src/trajectory.cpp
  src/exec_time.cpp)
add_library(fbsched::core ALIAS fbsched_core)
target_include_directories(fbsched_core PUBLIC include)
target_link_libraries(fbsched_core PUBLIC Eigen3::Eigen PRIVATE fbsched::warnings)
