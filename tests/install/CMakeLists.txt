# SPDX-License-Identifier: Apache-2.0
# Install and package tests (label install): no DDS traffic.
find_program(FBSCHED_BASH bash REQUIRED)

# Installs this build into a temporary prefix, builds tests/install/consumer
# against it with find_package(fbsched), runs it, and runs the installed fbsched
# with no FBSCHED_DATA_DIR; builds examples/policy-plugin the same way and runs
# its policy in the installed fbsched, Python module and a distributed lockstep
# run (DDS domain 131, loopback: label distributed).
add_test(NAME install.find_package
  COMMAND ${FBSCHED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh
          ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/consumer ${PROJECT_VERSION}
          ${CMAKE_GENERATOR} ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR}/examples/policy-plugin
          $<TARGET_FILE:fbsched_example_load_ratio> 131 ${FBSCHED_PYTHON_EXECUTABLE})
set_tests_properties(install.find_package PROPERTIES LABELS "install;distributed" TIMEOUT 300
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

# cpack -G DEB, then apt-get install of the package in a Debian minbase chroot and
# fbsched simulate / fbsched-launch there (deb_test.sh). Label deb: root only (else
# skipped, exit 77); the first run on a machine debootstraps (cached afterwards).
add_test(NAME install.deb
  COMMAND ${FBSCHED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/deb_test.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
set_tests_properties(install.deb PROPERTIES LABELS "install;deb" TIMEOUT 900 SKIP_RETURN_CODE 77)
