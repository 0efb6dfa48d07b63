# SPDX-License-Identifier: Apache-2.0
# fbsched_idl_generate(<target> VENDOR fastdds|cyclonedds FILES <idl>...)
#
# Generates one vendor's type support for the IDL files into the build tree
# and wraps it in the static library <target>, which exports its own include
# directory. Each vendor gets its own directory and library because both
# generators emit headers with the same file names (fbsched_msg.h).
function(fbsched_idl_generate target)
  cmake_parse_arguments(ARG "" "VENDOR" "FILES" ${ARGN})
  if(NOT ARG_FILES)
    message(FATAL_ERROR "fbsched_idl_generate: FILES is required")
  endif()
  set(out_dir "${CMAKE_CURRENT_BINARY_DIR}/idl_${ARG_VENDOR}")
  file(MAKE_DIRECTORY "${out_dir}")

  if(ARG_VENDOR STREQUAL "fastdds")
    find_program(FBSCHED_FASTDDSGEN fastddsgen REQUIRED)
    set(sources "")
    foreach(idl IN LISTS ARG_FILES)
      get_filename_component(stem "${idl}" NAME_WE)
      set(renamed "${out_dir}/${stem}.idl")
      add_custom_command(
        OUTPUT "${renamed}"
        COMMAND ${CMAKE_COMMAND} -DIN=${idl} -DOUT=${renamed}
                -P ${FBSCHED_TRANSPORT_CMAKE_DIR}/rename_idl_module.cmake
        DEPENDS "${idl}" ${FBSCHED_TRANSPORT_CMAKE_DIR}/rename_idl_module.cmake
        COMMENT "Preparing ${stem}.idl for fastddsgen"
        VERBATIM)
      set(outputs "${out_dir}/${stem}.cxx" "${out_dir}/${stem}.h"
                  "${out_dir}/${stem}PubSubTypes.cxx" "${out_dir}/${stem}PubSubTypes.h")
      # No -typeobject: Cyclone rejects Fast DDS's TYPE_INFORMATION and would
      # silently ignore the reader (BRIEF §5).
      add_custom_command(
        OUTPUT ${outputs}
        COMMAND ${FBSCHED_FASTDDSGEN} -replace -d "${out_dir}" "${renamed}"
        DEPENDS "${renamed}"
        COMMENT "fastddsgen ${stem}.idl"
        VERBATIM)
      list(APPEND sources ${outputs})
    endforeach()
    add_library(${target} STATIC ${sources})
    target_link_libraries(${target} PUBLIC fastrtps fastcdr)
  elseif(ARG_VENDOR STREQUAL "cyclonedds")
    # idlc_generate writes into CMAKE_CURRENT_BINARY_DIR; callers invoke this
    # from the backend's own directory, which keeps it apart from Fast DDS.
    idlc_generate(TARGET ${target}_idlc FILES ${ARG_FILES})
    add_library(${target} STATIC)
    target_link_libraries(${target} PRIVATE ${target}_idlc PUBLIC CycloneDDS::ddsc)
    set(out_dir "${CMAKE_CURRENT_BINARY_DIR}")
  else()
    message(FATAL_ERROR "fbsched_idl_generate: unknown VENDOR '${ARG_VENDOR}'")
  endif()
  # Generated code is not ours to lint: no fbsched::warnings here.
  set_target_properties(${target} PROPERTIES POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} SYSTEM PUBLIC "${out_dir}")
endfunction()
