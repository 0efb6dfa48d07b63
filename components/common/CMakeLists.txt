# SPDX-License-Identifier: Apache-2.0
# What the components' thin mains share: argument parsing, each node's
# options from the command line, and running nodes with signals wired to
# the runtime's stop. The components themselves are nodes in src/nodes.
add_library(fbsched_component src/args.cpp src/main.cpp)
add_library(fbsched::component ALIAS fbsched_component)
target_include_directories(fbsched_component PUBLIC include)
target_link_libraries(fbsched_component PUBLIC fbsched::nodes fbsched::node fbsched::transport
  fbsched::config PRIVATE fbsched::warnings)

# Argument parsing and the policy registry: for the fbsched CLI.
add_library(fbsched_component_args src/args.cpp)
add_library(fbsched::component_args ALIAS fbsched_component_args)
target_include_directories(fbsched_component_args PUBLIC include)
target_link_libraries(fbsched_component_args PUBLIC fbsched::nodes PRIVATE fbsched::warnings)
