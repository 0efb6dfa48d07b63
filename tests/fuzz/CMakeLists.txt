# SPDX-License-Identifier: Apache-2.0
# libFuzzer targets (issue 11): built only with FBSCHED_FUZZ=ON, i.e. the `sanitize`
# preset (clang, ASan + UBSan + fuzzer coverage on every target). Each target runs
# as a ctest (label fuzz) for a short fixed time over its committed seed corpus
# (corpus/<target>/); new inputs go to the build tree, never to the sources.
# Long runs: scripts/fuzz-long.sh; results in docs/reliability.md.
set(FBSCHED_FUZZ_SECONDS 10 CACHE STRING "Seconds each fuzz target runs in ctest")

set(_transport_src ${PROJECT_SOURCE_DIR}/src/transport/src)
# Every fuzz target, for scripts/test.sh: cmake --build ... --target fbsched_fuzz_targets.
add_custom_target(fbsched_fuzz_targets)
# fbsched_fuzz_target(NAME SOURCES ... LIBS ... [INCLUDES ...] [CORPUS dir]): CORPUS
# defaults to NAME (corpus/NAME).
function(fbsched_fuzz_target name)
  cmake_parse_arguments(F "" "CORPUS" "SOURCES;LIBS;INCLUDES" ${ARGN})
  if(NOT F_CORPUS)
    set(F_CORPUS ${name})
  endif()
  add_executable(${name} ${F_SOURCES})
  target_link_libraries(${name} PRIVATE ${F_LIBS})
  target_include_directories(${name} PRIVATE ${F_INCLUDES})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  add_dependencies(fbsched_fuzz_targets ${name})
  set(_work ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  file(MAKE_DIRECTORY ${_work}/new ${_work}/artifacts)
  # -timeout: one input taking over 10 s is a hang; -rss_limit_mb: a leak or an
  # unbounded allocation is a finding, not a swap storm.
  add_test(NAME fuzz.${name}
    COMMAND $<TARGET_FILE:${name}>
      -max_total_time=${FBSCHED_FUZZ_SECONDS} -timeout=10 -rss_limit_mb=2048 -max_len=65536
      -print_final_stats=1 -artifact_prefix=${_work}/artifacts/
      ${_work}/new ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${F_CORPUS})
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 120 ENVIRONMENT
    "LSAN_OPTIONS=suppressions=${PROJECT_SOURCE_DIR}/tests/lsan.supp;ASAN_OPTIONS=new_delete_type_mismatch=0")
endfunction()

fbsched_fuzz_target(fuzz_scenario SOURCES scenario_fuzz.cpp LIBS fbsched::config)
fbsched_fuzz_target(fuzz_deployment SOURCES deployment_fuzz.cpp LIBS fbsched::launch)
if(TARGET fbsched_transport_core)
  fbsched_fuzz_target(fuzz_qos SOURCES qos_fuzz.cpp LIBS fbsched_transport_core)
  fbsched_fuzz_target(fuzz_command SOURCES command_fuzz.cpp
    LIBS fbsched::wire fbsched::sim fbsched_transport_core INCLUDES ${_transport_src})
endif()
fbsched_fuzz_target(fuzz_design SOURCES design_fuzz.cpp LIBS fbsched::fuzzy)
if(TARGET fbsched_transport_fastdds)
  fbsched_fuzz_target(fuzz_cdr_fastdds SOURCES cdr_fastdds_fuzz.cpp CORPUS cdr
    LIBS fbsched_transport_fastdds fbsched_idl_fastdds fastrtps fastcdr
    INCLUDES ${_transport_src} ${PROJECT_SOURCE_DIR}/src/transport)
endif()
if(TARGET fbsched_transport_cyclonedds)
  fbsched_fuzz_target(fuzz_cdr_cyclonedds SOURCES cdr_cyclonedds_fuzz.cpp CORPUS cdr
    LIBS fbsched_transport_cyclonedds fbsched_idl_cyclonedds CycloneDDS::ddsc
    INCLUDES ${_transport_src} ${PROJECT_SOURCE_DIR}/src/transport)
endif()

# Writes one valid sample of every wire type, in the fuzz targets' input format,
# into corpus/cdr/ (how the committed CDR seeds were made; see corpus/README.md).
if(TARGET fbsched_transport_fastdds)
  add_executable(fbsched_fuzz_cdr_seeds cdr_seeds.cpp)
  target_include_directories(fbsched_fuzz_cdr_seeds PRIVATE ${_transport_src} ${PROJECT_SOURCE_DIR}/src/transport)
  target_link_libraries(fbsched_fuzz_cdr_seeds PRIVATE fbsched_transport_fastdds fbsched_idl_fastdds fastrtps fastcdr)
endif()
