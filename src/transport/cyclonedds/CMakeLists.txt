# SPDX-License-Identifier: Apache-2.0
# The Cyclone DDS backend: the only place (with its generated code) that sees
# Cyclone DDS headers.
fbsched_idl_generate(fbsched_idl_cyclonedds VENDOR cyclonedds FILES ${FBSCHED_IDL_FILES})

add_library(fbsched_transport_cyclonedds STATIC backend.cpp convert.cpp)
target_include_directories(fbsched_transport_cyclonedds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(fbsched_transport_cyclonedds
  PUBLIC fbsched_transport_core
  PRIVATE fbsched_idl_cyclonedds CycloneDDS::ddsc fbsched::warnings)

# DDS Security: Debian ships Cyclone's builtin plugins outside the library path
# (<libdir>/libddsc0debian); the backend names them by absolute path.
find_library(FBSCHED_CYCLONEDDS_SECURITY_AUTH NAMES dds_security_auth
  PATH_SUFFIXES libddsc0debian ${CMAKE_LIBRARY_ARCHITECTURE}/libddsc0debian)
if(FBSCHED_CYCLONEDDS_SECURITY_AUTH)
  get_filename_component(_cdds_sec_dir "${FBSCHED_CYCLONEDDS_SECURITY_AUTH}" DIRECTORY)
else()
  set(_cdds_sec_dir "")
  message(STATUS "fbsched transport: Cyclone DDS security plugins not found; DDS Security on "
                 "Cyclone loads them by name from the library path")
endif()
target_compile_definitions(fbsched_transport_cyclonedds PRIVATE
  FBSCHED_CYCLONEDDS_SECURITY_DIR="${_cdds_sec_dir}")
