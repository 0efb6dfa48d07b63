# SPDX-License-Identifier: Apache-2.0
# Transport tests: the contract suite once per (writer, reader) vendor pair,
# with the writer in a separate process; configuration and bad-input tests;
# a loopback-only check under strace. Each ctest test gets its own DDS domain
# (60..69) so that ctest -j never lets two tests discover each other.

# The message table against idl/fbsched_msg.idl, and the bound checks
# derived from it: no DDS, so it runs whatever vendors are built.
add_executable(fbsched_transport_msg_table_test msg_table_test.cpp)
target_include_directories(fbsched_transport_msg_table_test PRIVATE ${PROJECT_SOURCE_DIR}/src/transport/src)
target_link_libraries(fbsched_transport_msg_table_test PRIVATE
  fbsched_transport_core GTest::gtest_main fbsched::warnings)
target_compile_definitions(fbsched_transport_msg_table_test PRIVATE
  FBSCHED_IDL_FILE="${PROJECT_SOURCE_DIR}/idl/fbsched_msg.idl")
add_test(NAME transport.msg_table COMMAND fbsched_transport_msg_table_test)
set_tests_properties(transport.msg_table PROPERTIES TIMEOUT 60 LABELS "transport")

if(NOT TARGET fbsched_transport OR NOT FBSCHED_TRANSPORT_VENDORS)
  return()
endif()

add_executable(fbsched_transport_peer peer.cpp)
target_link_libraries(fbsched_transport_peer PRIVATE fbsched::transport fbsched::warnings)

add_library(fbsched_test_child STATIC child_process.cpp)
target_include_directories(fbsched_test_child PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fbsched_test_child PRIVATE fbsched::warnings)

foreach(t contract config)
  add_executable(fbsched_transport_${t}_test ${t}_test.cpp)
  target_link_libraries(fbsched_transport_${t}_test PRIVATE
    fbsched::transport fbsched_test_child GTest::gtest_main fbsched::warnings)
  target_compile_definitions(fbsched_transport_${t}_test PRIVATE
    FBSCHED_TEST_PEER="$<TARGET_FILE:fbsched_transport_peer>")
  add_dependencies(fbsched_transport_${t}_test fbsched_transport_peer)
endforeach()

# Every topic type once through each vendor pair, in this process: run by
# hand per pair (FBSCHED_TEST_WRITER/READER/DOMAIN); ctest runs the cross
# pair, which needs both converters to agree.
add_executable(fbsched_transport_roundtrip_test roundtrip_test.cpp)
target_link_libraries(fbsched_transport_roundtrip_test PRIVATE
  fbsched::transport GTest::gtest_main fbsched::warnings)

set(_domain 60)
foreach(w IN LISTS FBSCHED_TRANSPORT_VENDORS)
  foreach(r IN LISTS FBSCHED_TRANSPORT_VENDORS)
    add_test(NAME transport.contract.${w}-to-${r} COMMAND fbsched_transport_contract_test)
    set_tests_properties(transport.contract.${w}-to-${r} PROPERTIES
      ENVIRONMENT "FBSCHED_TEST_WRITER=${w};FBSCHED_TEST_READER=${r};FBSCHED_TEST_DOMAIN=${_domain}"
      TIMEOUT 180 LABELS "transport")
    math(EXPR _domain "${_domain} + 1")
  endforeach()
endforeach()

list(GET FBSCHED_TRANSPORT_VENDORS 0 _rt_w)
list(GET FBSCHED_TRANSPORT_VENDORS -1 _rt_r)
add_test(NAME transport.roundtrip COMMAND fbsched_transport_roundtrip_test)
set_tests_properties(transport.roundtrip PROPERTIES
  ENVIRONMENT "FBSCHED_TEST_WRITER=${_rt_w};FBSCHED_TEST_READER=${_rt_r};FBSCHED_TEST_DOMAIN=67"
  TIMEOUT 120 LABELS "transport")

add_test(NAME transport.config COMMAND fbsched_transport_config_test)
set_tests_properties(transport.config PROPERTIES
  ENVIRONMENT "FBSCHED_TEST_DOMAIN=68" TIMEOUT 120 LABELS "transport")

# Every destination address of a cross-vendor contract run must be loopback.
# The cases chosen carry discovery, keyed traffic, rejected samples and QoS
# mismatches, but assert no latency: strace slows every system call, and the
# timing claims are checked by the contract suites themselves.
find_program(FBSCHED_STRACE strace)
if(FBSCHED_STRACE)
  list(GET FBSCHED_TRANSPORT_VENDORS 0 _w)
  list(GET FBSCHED_TRANSPORT_VENDORS -1 _r)
  add_test(NAME transport.loopback_only
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_loopback.sh ${FBSCHED_STRACE}
            $<TARGET_FILE:fbsched_transport_contract_test>
            "--gtest_filter=*KeyedInstances*:*IdlBound*:*IncompatibleQos*"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(transport.loopback_only PROPERTIES
    ENVIRONMENT "FBSCHED_TEST_WRITER=${_w};FBSCHED_TEST_READER=${_r};FBSCHED_TEST_DOMAIN=69"
    TIMEOUT 180 LABELS "transport")
  # The vendors' own variables (FASTRTPS_/FASTDDS_DEFAULT_PROFILES_FILE, CYCLONEDDS_URI)
  # naming the shipped files: honoured, and still loopback only (issue 14).
  add_test(NAME transport.profiles
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_profiles.sh ${FBSCHED_STRACE} ${PROJECT_SOURCE_DIR}
            ${CMAKE_BINARY_DIR}/bin 117
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
  set_tests_properties(transport.profiles PROPERTIES TIMEOUT 120 LABELS "transport"
    ENVIRONMENT "FBSCHED_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()

if(FBSCHED_BUILD_BENCH)
  include(${CMAKE_CURRENT_SOURCE_DIR}/bench.cmake OPTIONAL)
endif()
