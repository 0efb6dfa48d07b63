# SPDX-License-Identifier: Apache-2.0
# The command-line layer of every executable (CLI11 stays inside it): options
# with descriptions, typed getters, one-line usage errors, the exit codes of
# docs/cli.md and --version.
find_package(CLI11 CONFIG REQUIRED)
add_library(fbsched_cli src/cli.cpp)
add_library(fbsched::cli ALIAS fbsched_cli)
target_include_directories(fbsched_cli PUBLIC include)
target_link_libraries(fbsched_cli PRIVATE CLI11::CLI11 fbsched::version fbsched::warnings)

# What the components' thin mains share: their options, each node's options
# from the command line, and running nodes with signals wired to the
# runtime's stop. The components themselves are nodes in src/nodes.
add_library(fbsched_component src/main.cpp)
add_library(fbsched::component ALIAS fbsched_component)
target_include_directories(fbsched_component PUBLIC include)
target_link_libraries(fbsched_component PUBLIC fbsched::cli fbsched::nodes fbsched::node
  fbsched::transport fbsched::config PRIVATE fbsched::warnings)
