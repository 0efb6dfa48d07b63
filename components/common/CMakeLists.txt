# The distributed components as classes (one run_* function each), shared by
# the thin mains in components/<name>/ and by the tests.
add_library(fbsched_component
  src/args.cpp
  src/runtime.cpp
  src/policies.cpp
  src/dds_ports.cpp
  src/executor.cpp
  src/plant.cpp
  src/scheduler.cpp
  src/logger.cpp
  src/realtime.cpp
  src/trace_publisher.cpp)
add_library(fbsched::component ALIAS fbsched_component)
target_include_directories(fbsched_component PUBLIC include)
target_link_libraries(fbsched_component
  PUBLIC fbsched::transport fbsched::sim fbsched::report fbsched::config fbsched::sched fbsched::fuzzy
  PRIVATE fbsched::warnings)

# Argument parsing and the policy registry only: for executables without DDS.
add_library(fbsched_component_args src/args.cpp src/policies.cpp)
add_library(fbsched::component_args ALIAS fbsched_component_args)
target_include_directories(fbsched_component_args PUBLIC include)
target_link_libraries(fbsched_component_args PUBLIC fbsched::sched fbsched::fuzzy PRIVATE fbsched::warnings)
