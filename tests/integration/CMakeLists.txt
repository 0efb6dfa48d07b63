add_test(NAME cli.bad_input
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_bad_input.sh $<TARGET_FILE:fbsched> ${PROJECT_SOURCE_DIR})
set_tests_properties(cli.bad_input PROPERTIES
  ENVIRONMENT "FBSCHED_DATA_DIR=${PROJECT_SOURCE_DIR}/data" LABELS integration TIMEOUT 120)
