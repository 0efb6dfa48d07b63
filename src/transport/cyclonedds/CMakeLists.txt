# SPDX-License-Identifier: Apache-2.0
# The Cyclone DDS backend: the only place (with its generated code) that sees
# Cyclone DDS headers.
fbsched_idl_generate(fbsched_idl_cyclonedds VENDOR cyclonedds FILES ${FBSCHED_IDL_FILES})

add_library(fbsched_transport_cyclonedds STATIC backend.cpp convert.cpp)
target_include_directories(fbsched_transport_cyclonedds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(fbsched_transport_cyclonedds
  PUBLIC fbsched_transport_core
  PRIVATE fbsched_idl_cyclonedds CycloneDDS::ddsc fbsched::warnings)
