# SPDX-License-Identifier: Apache-2.0
# Two minimal outside monitors of an fbsched run (docs/topics.md, "Integrate
# with fbsched"): fbsched-monitor-c (C, Cyclone DDS, types through idlc) and
# fbsched-monitor-cpp (C++, Fast DDS, types through fastddsgen). They use only
# idl/fbsched_msg.idl and the vendors' own packages, no fbsched library.
#
# Inside the fbsched build they are built with it (FBSCHED_BUILD_EXAMPLES);
# on their own: cmake -S examples/monitor -B build/monitor [-DFBSCHED_IDL=.../fbsched_msg.idl].
# Generated code goes to the build tree only.
cmake_minimum_required(VERSION 3.20)  # idlc_generate() needs it
if(NOT PROJECT_NAME)
  project(fbsched_monitor_examples LANGUAGES C CXX)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
endif()

set(FBSCHED_IDL "${CMAKE_CURRENT_SOURCE_DIR}/../../idl/fbsched_msg.idl" CACHE FILEPATH
    "fbsched's IDL file, the only fbsched input of the monitors")

set(_warnings -Wall -Wextra)
if(FBSCHED_WERROR)
  list(APPEND _warnings -Werror)
endif()

# C on Cyclone DDS: idlc_generate() comes with the CycloneDDS CMake package.
find_package(CycloneDDS QUIET)
if(CycloneDDS_FOUND)
  idlc_generate(TARGET fbsched_monitor_idl_c FILES "${FBSCHED_IDL}")
  add_executable(fbsched-monitor-c c/monitor.c)
  target_link_libraries(fbsched-monitor-c PRIVATE fbsched_monitor_idl_c CycloneDDS::ddsc)
  target_compile_options(fbsched-monitor-c PRIVATE ${_warnings})
  set_target_properties(fbsched-monitor-c PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON)
else()
  message(STATUS "fbsched monitor examples: Cyclone DDS not found, fbsched-monitor-c not built")
endif()

# C++ on Fast DDS: fastddsgen without -typeobject (Cyclone would ignore a reader
# that sends type information), into its own directory of the build tree.
find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
find_program(FBSCHED_MONITOR_FASTDDSGEN fastddsgen)
if(fastcdr_FOUND AND fastrtps_FOUND AND FBSCHED_MONITOR_FASTDDSGEN)
  set(_out "${CMAKE_CURRENT_BINARY_DIR}/fastddsgen")
  file(MAKE_DIRECTORY "${_out}")
  get_filename_component(_stem "${FBSCHED_IDL}" NAME_WE)
  set(_gen "${_out}/${_stem}.cxx" "${_out}/${_stem}.h" "${_out}/${_stem}PubSubTypes.cxx"
           "${_out}/${_stem}PubSubTypes.h")
  add_custom_command(OUTPUT ${_gen}
    COMMAND ${FBSCHED_MONITOR_FASTDDSGEN} -replace -d "${_out}" "${FBSCHED_IDL}"
    DEPENDS "${FBSCHED_IDL}" COMMENT "fastddsgen ${_stem}.idl (monitor example)" VERBATIM)
  add_executable(fbsched-monitor-cpp cpp/monitor.cpp ${_gen})
  target_include_directories(fbsched-monitor-cpp SYSTEM PRIVATE "${_out}")
  target_link_libraries(fbsched-monitor-cpp PRIVATE fastrtps fastcdr)
  # Generated code is not ours to lint: the warnings apply to monitor.cpp only.
  set_source_files_properties(cpp/monitor.cpp PROPERTIES COMPILE_OPTIONS "${_warnings}")
else()
  message(STATUS "fbsched monitor examples: Fast DDS or fastddsgen not found, "
                 "fbsched-monitor-cpp not built")
endif()
