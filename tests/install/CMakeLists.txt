# SPDX-License-Identifier: Apache-2.0
# Install and package tests (label install): no DDS traffic.
find_program(FBSCHED_BASH bash REQUIRED)

# Installs this build into a temporary prefix, builds tests/install/consumer
# against it with find_package(fbsched), runs it, and runs the installed fbsched
# with no FBSCHED_DATA_DIR.
add_test(NAME install.find_package
  COMMAND ${FBSCHED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
          ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${PROJECT_VERSION}
          ${CMAKE_GENERATOR} ${CMAKE_CXX_COMPILER})
set_tests_properties(install.find_package PROPERTIES LABELS install TIMEOUT 240
  RUN_SERIAL TRUE)

# Every executable's --version: exit 0, the project version and both vendors.
set(_programs fbsched fbsched-launch fbsched-plant fbsched-executor fbsched-scheduler
    fbsched-logger fbsched-fuzzy-table)
set(_files "")
foreach(p IN LISTS _programs)
  list(APPEND _files $<TARGET_FILE:${p}>)
endforeach()
add_test(NAME install.version
  COMMAND ${FBSCHED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/version_test.sh ${PROJECT_VERSION} ${_files})
set_tests_properties(install.version PROPERTIES LABELS install TIMEOUT 30)
