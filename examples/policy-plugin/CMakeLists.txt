# SPDX-License-Identifier: Apache-2.0
# A policy plug-in built out of tree against an installed fbsched
# (docs/plugins.md): cmake -S . -B build -DCMAKE_PREFIX_PATH=<fbsched prefix>.
cmake_minimum_required(VERSION 3.20)
project(fbsched_policy_plugin_example LANGUAGES CXX)

find_package(fbsched 0.2 REQUIRED)

# A MODULE library: loaded with dlopen, never linked against. fbsched::plugin_api
# carries the headers only; the plug-in links no fbsched library.
add_library(load_ratio_policy MODULE load_ratio.cpp)
target_link_libraries(load_ratio_policy PRIVATE fbsched::plugin_api)
# Export nothing but the descriptor symbol that FBSCHED_POLICY_PLUGIN defines.
set_target_properties(load_ratio_policy PROPERTIES CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
