# SPDX-License-Identifier: Apache-2.0
# Warnings as an INTERFACE target that every fbsched target links privately.
add_library(fbsched_warnings INTERFACE)
add_library(fbsched::warnings ALIAS fbsched_warnings)
target_compile_options(fbsched_warnings INTERFACE
  -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
  # GCC 12 reports false -Wrestrict positives inside std::string concatenation (GCC PR 105329).
  $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>
  $<$<BOOL:${FBSCHED_WERROR}>:-Werror>)
