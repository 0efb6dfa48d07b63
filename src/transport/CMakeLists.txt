# SPDX-License-Identifier: Apache-2.0
# fbsched's DDS transport: vendor-neutral API (fbsched::transport), the plain
# message structs (fbsched::msg), and one backend library per DDS vendor.
cmake_minimum_required(VERSION 3.20)  # idlc_generate() needs it in a subdirectory

find_package(fastcdr QUIET)
find_package(fastrtps QUIET)
find_package(CycloneDDS QUIET)
set(_fast_found OFF)
if(fastrtps_FOUND AND fastcdr_FOUND)
  set(_fast_found ON)
endif()
option(FBSCHED_WITH_FASTDDS "Build the Fast DDS backend" ${_fast_found})
option(FBSCHED_WITH_CYCLONEDDS "Build the Cyclone DDS backend" ${CycloneDDS_FOUND})

set(FBSCHED_TRANSPORT_CMAKE_DIR "${CMAKE_CURRENT_SOURCE_DIR}/cmake" CACHE INTERNAL "")
include(${FBSCHED_TRANSPORT_CMAKE_DIR}/FbschedIdl.cmake)
set(FBSCHED_IDL_FILES "${PROJECT_SOURCE_DIR}/idl/fbsched_msg.idl")

# Plain message structs: no DDS, usable by the in-process runner too.
add_library(fbsched_msg INTERFACE)
add_library(fbsched::msg ALIAS fbsched_msg)
target_include_directories(fbsched_msg INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(fbsched_msg INTERFACE cxx_std_20)

# The default loopback configurations and QoS profiles are compiled in, so a
# binary applies them wherever it runs.
set(_embed_sources
  "${PROJECT_SOURCE_DIR}/deploy/qos/fbsched-qos.yaml"
  "${PROJECT_SOURCE_DIR}/deploy/dds/fastdds-loopback.xml"
  "${PROJECT_SOURCE_DIR}/deploy/dds/cyclonedds-loopback.xml"
  "${PROJECT_SOURCE_DIR}/deploy/dds/cyclonedds-shm.xml")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_embed_sources})
file(READ "${PROJECT_SOURCE_DIR}/deploy/qos/fbsched-qos.yaml" FBSCHED_QOS_YAML)
file(READ "${PROJECT_SOURCE_DIR}/deploy/dds/fastdds-loopback.xml" FBSCHED_FASTDDS_XML)
file(READ "${PROJECT_SOURCE_DIR}/deploy/dds/cyclonedds-loopback.xml" FBSCHED_CYCLONEDDS_XML)
file(READ "${PROJECT_SOURCE_DIR}/deploy/dds/cyclonedds-shm.xml" FBSCHED_CYCLONEDDS_SHM_XML)
configure_file(src/embedded.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp @ONLY)

# Vendor-free pieces the backends build on.
add_library(fbsched_transport_core STATIC
  src/endpoint_state.cpp
  src/events.cpp
  src/log.cpp
  src/qos.cpp
  src/security.cpp
  src/shared_memory.cpp
  src/validate.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/embedded.cpp)
target_include_directories(fbsched_transport_core
  PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
# QoS files are read through fbsched::yaml, the checked reader in src/config (no other
# fbsched dependency, so the graph stays acyclic).
target_link_libraries(fbsched_transport_core PUBLIC fbsched::msg PRIVATE fbsched::yaml fbsched::warnings)
set_target_properties(fbsched_transport_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

set(FBSCHED_TRANSPORT_VENDORS "")
if(FBSCHED_WITH_FASTDDS)
  add_subdirectory(fastdds)
  list(APPEND FBSCHED_TRANSPORT_VENDORS fastdds)
endif()
if(FBSCHED_WITH_CYCLONEDDS)
  add_subdirectory(cyclonedds)
  list(APPEND FBSCHED_TRANSPORT_VENDORS cyclonedds)
endif()
if(NOT FBSCHED_TRANSPORT_VENDORS)
  message(WARNING "fbsched transport: no DDS vendor enabled; participants cannot be created")
endif()
set(FBSCHED_TRANSPORT_VENDORS ${FBSCHED_TRANSPORT_VENDORS} CACHE INTERNAL "DDS backends built")

list(GET FBSCHED_TRANSPORT_VENDORS 0 _first_vendor)
set(FBSCHED_DEFAULT_DDS_VENDOR "${_first_vendor}" CACHE STRING
    "DDS vendor used when neither --dds-vendor, FBSCHED_DDS_VENDOR nor the deployment names one")
if(FBSCHED_TRANSPORT_VENDORS AND NOT FBSCHED_DEFAULT_DDS_VENDOR IN_LIST FBSCHED_TRANSPORT_VENDORS)
  message(FATAL_ERROR "FBSCHED_DEFAULT_DDS_VENDOR=${FBSCHED_DEFAULT_DDS_VENDOR} is not built "
                      "(built: ${FBSCHED_TRANSPORT_VENDORS})")
endif()
message(STATUS "fbsched transport: backends ${FBSCHED_TRANSPORT_VENDORS}, default ${FBSCHED_DEFAULT_DDS_VENDOR}")
# The launcher resolves each process's vendor itself, down to this same default.
if(TARGET fbsched_launch AND FBSCHED_DEFAULT_DDS_VENDOR)
  target_compile_definitions(fbsched_launch PRIVATE
    FBSCHED_LAUNCH_DEFAULT_VENDOR="${FBSCHED_DEFAULT_DDS_VENDOR}")
endif()

# One registration call per enabled backend: the choice is by name at run time.
set(FBSCHED_BACKEND_DECLS "")
set(FBSCHED_BACKEND_CALLS "")
foreach(v IN LISTS FBSCHED_TRANSPORT_VENDORS)
  string(APPEND FBSCHED_BACKEND_DECLS "void register_${v}_backend(BackendRegistry& registry);\n")
  string(APPEND FBSCHED_BACKEND_CALLS "  register_${v}_backend(registry);\n")
endforeach()
configure_file(src/builtin_backends.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_backends.cpp @ONLY)

add_library(fbsched_transport STATIC
  src/participant.cpp
  inproc/backend.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_backends.cpp)
add_library(fbsched::transport ALIAS fbsched_transport)
target_link_libraries(fbsched_transport PUBLIC fbsched_transport_core PRIVATE fbsched::warnings)
foreach(v IN LISTS FBSCHED_TRANSPORT_VENDORS)
  target_link_libraries(fbsched_transport PRIVATE fbsched_transport_${v})
endforeach()
target_compile_features(fbsched_transport PUBLIC cxx_std_20)
