# SPDX-License-Identifier: Apache-2.0
# Docs that run (label docs). docs_test.py says how blocks run and how to mark one
# that cannot (<!-- not-run: REASON -->).
#   docs.sh.<file>  runs the shell blocks of README.md or docs/<file>.md against this
#                   build (one test per file; the ones that launch DDS processes use the
#                   shipped loopback deployments, so also label distributed).
#   docs.cpp        compiles and links every C++ block of those files against this
#                   build's libraries (fbsched_docs_samples, not part of `all`).
# Any change to a Markdown file re-runs CMake, so the tests follow the docs.
# As root, the blocks run in a private network namespace (docs_test.py), so their DDS
# participants meet no other test's. Otherwise: the shipped deployments' domains
# (19..23) and the docs' --domain examples (24, 25) are used by no other test, and the
# docs.sh tests that launch share a resource lock.
find_program(FBSCHED_DOCS_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH REQUIRED)
find_program(FBSCHED_BASH bash REQUIRED)
set(_docs_test ${CMAKE_CURRENT_SOURCE_DIR}/docs_test.py)
file(GLOB _docs_md CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/*.md)
set(_docs_md ${PROJECT_SOURCE_DIR}/README.md ${_docs_md})
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${_docs_md} ${_docs_test})

foreach(md IN LISTS _docs_md)
  get_filename_component(_name ${md} NAME_WE)
  file(READ ${md} _text)
  set(_labels docs)
  if(_text MATCHES "fbsched-launch [^\n]*\\.yaml")
    list(APPEND _labels distributed)
  endif()
  add_test(NAME docs.sh.${_name}
    COMMAND ${FBSCHED_DOCS_PYTHON} ${_docs_test} run ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR} ${md})
  set_tests_properties(docs.sh.${_name} PROPERTIES LABELS "${_labels}" TIMEOUT 600)
  set(_locks "")
  if("distributed" IN_LIST _labels)
    list(APPEND _locks fbsched_docs_dds)
  endif()
  # A block that builds (cmake --build) runs ninja in this build tree: one at a time.
  if(_text MATCHES "cmake --build")
    list(APPEND _locks build_tree)
  endif()
  if(_locks)
    set_tests_properties(docs.sh.${_name} PROPERTIES RESOURCE_LOCK "${_locks}")
  endif()
endforeach()

# The runner itself, on tests/docs/fixtures (a failing, a timed-out and an unmarked block).
add_test(NAME docs.runner
  COMMAND ${FBSCHED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/runner_test.sh ${FBSCHED_DOCS_PYTHON}
          ${PROJECT_SOURCE_DIR} ${PROJECT_BINARY_DIR})
set_tests_properties(docs.runner PROPERTIES LABELS docs TIMEOUT 60)

# The C++ samples: one object library or executable per block, linking every
# public library (unused archives cost nothing).
set(_samples_dir ${CMAKE_CURRENT_BINARY_DIR}/samples)
execute_process(
  COMMAND ${FBSCHED_DOCS_PYTHON} ${_docs_test} extract-cpp ${PROJECT_SOURCE_DIR} ${_samples_dir} ${_docs_md}
  RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "tests/docs: extracting the C++ samples from the docs failed")
endif()
add_custom_target(fbsched_docs_samples)
function(fbsched_docs_sample name file has_main where)
  if(has_main)
    add_executable(docs_sample_${name} EXCLUDE_FROM_ALL ${file})
  else()
    add_library(docs_sample_${name} OBJECT EXCLUDE_FROM_ALL ${file})
  endif()
  target_link_libraries(docs_sample_${name} PRIVATE
    fbsched::nodes fbsched::node fbsched::wire fbsched::transport fbsched::msg fbsched::launch
    fbsched::report fbsched::sim fbsched::fuzzy fbsched::config fbsched::sched fbsched::kernel
    fbsched::core fbsched::version fbsched::policies fbsched::plugin fbsched::plugin_api)
  set_target_properties(docs_sample_${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${_samples_dir})
  add_dependencies(fbsched_docs_samples docs_sample_${name})
endfunction()
include(${_samples_dir}/samples.cmake)
add_test(NAME docs.cpp
  COMMAND ${CMAKE_COMMAND} --build ${PROJECT_BINARY_DIR} --target fbsched_docs_samples)
set_tests_properties(docs.cpp PROPERTIES LABELS docs TIMEOUT 300 RESOURCE_LOCK build_tree)
