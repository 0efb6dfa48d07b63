# The Fast DDS backend: the only place (with its generated code) that sees
# Fast DDS headers.
fbsched_idl_generate(fbsched_idl_fastdds VENDOR fastdds FILES ${FBSCHED_IDL_FILES})

add_library(fbsched_transport_fastdds STATIC backend.cpp convert.cpp)
target_include_directories(fbsched_transport_fastdds PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/../src)
target_link_libraries(fbsched_transport_fastdds
  PUBLIC fbsched_transport_core
  PRIVATE fbsched_idl_fastdds fastrtps fastcdr fbsched::warnings)
