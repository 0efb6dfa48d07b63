# SPDX-License-Identifier: Apache-2.0
# Network namespaces as hosts (issue 12): tests/support/netns.sh, shared by the multi-host, loss
# and real-time-under-loss tests, and fbsched-netshim, its LD_PRELOAD stand-in for netem's delay,
# duplication and reordering (docs/multi-host.md).
find_package(Threads REQUIRED)
add_library(fbsched-netshim SHARED netshim.c)
# Not fbsched::warnings: -Wpedantic rejects the dlsym() casts and glibc's transparent-union
# sendto() prototype that an LD_PRELOAD shim must match.
target_compile_options(fbsched-netshim PRIVATE -Wall -Wextra -Wshadow -Wconversion
  -Wno-sign-conversion $<$<BOOL:${FBSCHED_WERROR}>:-Werror>)
set_target_properties(fbsched-netshim PROPERTIES C_STANDARD 11 C_EXTENSIONS ON PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
target_link_libraries(fbsched-netshim PRIVATE ${CMAKE_DL_LIBS} Threads::Threads)

add_test(NAME netns.harness COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/netns_test.sh
  $<TARGET_FILE:fbsched-netshim>)
set_tests_properties(netns.harness PROPERTIES LABELS "netns" TIMEOUT 180 SKIP_RETURN_CODE 77)
