add_library(fbsched_fuzzy
  src/design.cpp
  src/table_gen.cpp
  src/online_policy.cpp
  src/cli.cpp)
add_library(fbsched::fuzzy ALIAS fbsched_fuzzy)
target_include_directories(fbsched_fuzzy PUBLIC include)
target_compile_features(fbsched_fuzzy PUBLIC cxx_std_20)
# fuzzylite stays out of the public headers, so consumers need not see it.
target_link_libraries(fbsched_fuzzy
  PUBLIC fbsched::sched
  PRIVATE PkgConfig::FUZZYLITE fbsched::yaml fbsched::report fbsched::warnings)

add_executable(fbsched-fuzzy-table tools/fuzzy_table.cpp)
target_link_libraries(fbsched-fuzzy-table PRIVATE fbsched::fuzzy_table_cli fbsched::warnings)

# The membership-function search of docs/fuzzy.md §2 (run by hand).
add_executable(fbsched-fuzzy-search tools/mf_search.cpp)
target_link_libraries(fbsched-fuzzy-search PRIVATE fbsched::fuzzy fbsched::cli fbsched::warnings)
