# SPDX-License-Identifier: Apache-2.0
add_library(fbsched_sim
  src/plant_sim.cpp
  src/executor.cpp
  src/simulate.cpp
  src/local_scheduler.cpp
  src/acceptance.cpp
  src/plant_host.cpp
  src/trace.cpp
  src/sweep.cpp
  src/sweep_stats.cpp
  src/predictor.cpp)
add_library(fbsched::sim ALIAS fbsched_sim)
target_include_directories(fbsched_sim PUBLIC include)
target_link_libraries(fbsched_sim PUBLIC fbsched::config fbsched::core fbsched::kernel fbsched::sched
  PRIVATE fbsched::warnings)
