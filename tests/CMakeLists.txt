find_package(GTest REQUIRED)
include(GoogleTest)
add_subdirectory(unit)
foreach(dir support fuzzy plugin python transport node integration bench launch docs cli)
  if(dir IN_LIST FBSCHED_DEV_SKIP)
    continue()
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
if(FBSCHED_FUZZ)
  add_subdirectory(fuzz)
endif()

# Style: clang-format over every tracked source (scripts/check-format.sh), and clang-tidy
# (scripts/tidy.sh) over the light translation units of src/ and components/. The whole tree
# under clang-tidy takes too long for the test command: run scripts/tidy.sh for that.
find_program(FBSCHED_CLANG_FORMAT NAMES clang-format-14 clang-format)
if(FBSCHED_CLANG_FORMAT)
  add_test(NAME style.clang_format COMMAND ${PROJECT_SOURCE_DIR}/scripts/check-format.sh)
  set_tests_properties(style.clang_format PROPERTIES LABELS style TIMEOUT 120
    SKIP_RETURN_CODE 77 ENVIRONMENT "CLANG_FORMAT=${FBSCHED_CLANG_FORMAT}")
endif()
find_program(FBSCHED_CLANG_TIDY NAMES clang-tidy-14 clang-tidy)
set(FBSCHED_TIDY_QUICK_REGEX "^src/(kernel|node|wire|report)/" CACHE STRING
  "Translation units (regex on the path from the source root) style.clang_tidy checks")
if(FBSCHED_CLANG_TIDY)
  # 90 s alone on 2 cores (CI, 2026-12-16); 300 s ran out once while two builds shared the machine.
  add_test(NAME style.clang_tidy
    COMMAND ${PROJECT_SOURCE_DIR}/scripts/tidy.sh ${PROJECT_BINARY_DIR} "${FBSCHED_TIDY_QUICK_REGEX}")
  set_tests_properties(style.clang_tidy PROPERTIES LABELS style TIMEOUT 900
    ENVIRONMENT "CLANG_TIDY=${FBSCHED_CLANG_TIDY}")
endif()
