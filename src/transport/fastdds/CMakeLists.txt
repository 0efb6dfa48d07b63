# SPDX-License-Identifier: Apache-2.0
# The Fast DDS backend: the only place (with its generated code) that sees
# Fast DDS headers.
fbsched_idl_generate(fbsched_idl_fastdds VENDOR fastdds FILES ${FBSCHED_IDL_FILES})

add_library(fbsched_transport_fastdds STATIC backend.cpp convert.cpp)
target_include_directories(fbsched_transport_fastdds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(fbsched_transport_fastdds
  PUBLIC fbsched_transport_core
  PRIVATE fbsched_idl_fastdds fastrtps fastcdr fbsched::warnings)

# Raw Fast DDS ping-pong: the baseline tools/bench-transport.sh compares
# fbsched's API against. Not part of ctest.
if(FBSCHED_BUILD_BENCH)
  add_executable(fbsched_bench_raw_fastdds bench/raw_pingpong.cpp)
  target_include_directories(fbsched_bench_raw_fastdds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
  target_link_libraries(fbsched_bench_raw_fastdds PRIVATE
    fbsched_idl_fastdds fbsched_transport_core fastrtps fastcdr fbsched::warnings)
endif()
