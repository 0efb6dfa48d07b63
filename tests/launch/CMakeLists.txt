# SPDX-License-Identifier: Apache-2.0
# A scripted stand-in component; it lands in <build>/bin next to fbsched-launch,
# so deployments can name it as `component: test-child`.
add_executable(fbsched-test-child test_child.cpp)
target_link_libraries(fbsched-test-child PRIVATE fbsched::warnings)

add_executable(launch_tests deployment_test.cpp status_test.cpp launcher_test.cpp run_test.cpp
  hosts_test.cpp)
target_link_libraries(launch_tests PRIVATE fbsched::launch GTest::gtest_main fbsched::warnings)
# Hosts.EveryHostsLauncherNamesTheSameRun names real components (executor, scheduler): the
# launcher checks that their executables exist, so the sanitizer stage must build them too.
add_dependencies(launch_tests fbsched-launch fbsched-test-child fbsched-executor fbsched-scheduler)
target_compile_definitions(launch_tests PRIVATE
  FBSCHED_LAUNCH_EXE="$<TARGET_FILE:fbsched-launch>"
  FBSCHED_BIN_DIR="$<TARGET_FILE_DIR:fbsched-test-child>"
  FBSCHED_LAUNCH_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data"
  FBSCHED_DEPLOY_DIR="${PROJECT_SOURCE_DIR}/deploy")
# Each case starts and reaps its own processes; the timeout is a backstop for a hang.
gtest_discover_tests(launch_tests PROPERTIES TIMEOUT 30 LABELS launch)

# Vendor and domain precedence under the launcher (flag > environment > deployment >
# default): --dry-run cases, bad values, and one real mixed run on domain 116 (issue 14).
find_program(FBSCHED_BASH bash REQUIRED)
add_test(NAME launch.env_precedence
  COMMAND ${FBSCHED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/env_precedence.sh ${CMAKE_BINARY_DIR}/bin
          ${PROJECT_SOURCE_DIR} 116 ${FBSCHED_DEFAULT_DDS_VENDOR})
set_tests_properties(launch.env_precedence PROPERTIES LABELS "launch;dist" TIMEOUT 120
  ENVIRONMENT "FBSCHED_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
