# SPDX-License-Identifier: Apache-2.0
# Policy plug-ins (docs/plugins.md).
# fbsched::plugin_api: the headers a plug-in is written against, and nothing
# to link: the policy interface (src/sched) and the descriptor macro.
add_library(fbsched_plugin_api INTERFACE)
add_library(fbsched::plugin_api ALIAS fbsched_plugin_api)
target_include_directories(fbsched_plugin_api INTERFACE include ${PROJECT_SOURCE_DIR}/src/sched/include)
target_compile_features(fbsched_plugin_api INTERFACE cxx_std_20)
target_link_libraries(fbsched_plugin_api INTERFACE fbsched::version)

# fbsched::plugin: the loader (dlopen and the ABI checks).
add_library(fbsched_plugin src/loader.cpp)
add_library(fbsched::plugin ALIAS fbsched_plugin)
target_include_directories(fbsched_plugin PUBLIC include)
target_link_libraries(fbsched_plugin PUBLIC fbsched::sched PRIVATE fbsched::plugin_api
  ${CMAKE_DL_LIBS} fbsched::warnings)
