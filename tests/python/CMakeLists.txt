# SPDX-License-Identifier: Apache-2.0
# The Python module against `fbsched simulate` (label python; no DDS).
if(TARGET fbsched_python)
  add_test(NAME python.module
    COMMAND ${FBSCHED_PYTHON_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/module_test.py
            $<TARGET_FILE:fbsched> ${PROJECT_SOURCE_DIR} $<TARGET_FILE:fbsched_example_load_ratio>)
  set_tests_properties(python.module PROPERTIES LABELS python TIMEOUT 120
    ENVIRONMENT "PYTHONPATH=${FBSCHED_PYTHON_PATH};FBSCHED_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endif()
