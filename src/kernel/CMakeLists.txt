# SPDX-License-Identifier: Apache-2.0
add_library(fbsched_kernel src/kernel.cpp)
add_library(fbsched::kernel ALIAS fbsched_kernel)
target_include_directories(fbsched_kernel PUBLIC include)
target_link_libraries(fbsched_kernel PRIVATE fbsched::warnings)
