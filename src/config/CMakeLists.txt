add_library(fbsched_config src/scenario.cpp)
add_library(fbsched::config ALIAS fbsched_config)
target_include_directories(fbsched_config PUBLIC include)
target_link_libraries(fbsched_config
  PUBLIC fbsched::core fbsched::kernel fbsched::sched
  PRIVATE yaml-cpp fbsched::warnings)
