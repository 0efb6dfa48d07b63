add_library(fbsched_sched
  src/policy.cpp
  src/host.cpp
  src/fuzzy_table.cpp)
add_library(fbsched::sched ALIAS fbsched_sched)
target_include_directories(fbsched_sched PUBLIC include)
target_compile_definitions(fbsched_sched PRIVATE FBSCHED_SOURCE_DATA_DIR="${FBSCHED_SOURCE_DATA_DIR}")
target_link_libraries(fbsched_sched PRIVATE fbsched::warnings)
