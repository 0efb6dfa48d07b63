# SPDX-License-Identifier: Apache-2.0
# Every executable's command line (docs/cli.md): --help, --version, an unknown
# option, --opt=value. One test per executable and fbsched subcommand; no DDS.
find_program(FBSCHED_BASH bash REQUIRED)
set(_scenario ${PROJECT_SOURCE_DIR}/deploy/scenarios/paper.yaml)
set(_deployment ${PROJECT_SOURCE_DIR}/deploy/paper-fastdds.yaml)
set(_missing "@TMP@/none.yaml: cannot open scenario file")

# NAME TARGET EXPECT_RC EXPECT_REGEX PREFIX... -- ARGS...
function(fbsched_cli_test name target rc regex)
  add_test(NAME cli.${name}
    COMMAND ${FBSCHED_BASH} ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:${target}>
            ${rc} ${regex} ${ARGN})
  set_tests_properties(cli.${name} PROPERTIES LABELS cli TIMEOUT 60
    ENVIRONMENT "FBSCHED_DATA_DIR=${PROJECT_SOURCE_DIR}/data")
endfunction()

fbsched_cli_test(fbsched.simulate fbsched 0 "policy ideal, r = 0.1, && ^outputs: @TMP@/o/$"
  simulate ${_scenario} -- --out=@TMP@/o --policy=ideal --noise=0.1 --no-jobs)
fbsched_cli_test(fbsched.sweep fbsched 0 "^ffs +0.20 +0.4893 "
  sweep ${_scenario} -- --policies=ffs --noise=0.2 --seeds=1 --quiet)
fbsched_cli_test(fbsched.fuzzy-table fbsched 0 "wrote @TMP@/t.txt"
  fuzzy-table paper -- --out=@TMP@/t.txt)
fbsched_cli_test(fbsched.policies fbsched 0 "^ffs +fuzzy feedback scheduler, look-up table"
  policies --)
fbsched_cli_test(fbsched.security.init fbsched 0 "^created CA @TMP@/s/ca/ca_cert.pem$ && ^identity w \\(monitor\\): @TMP@/s/identities/w$"
  security init @TMP@/s ${_deployment} -- --days=10 --monitor=w)
fbsched_cli_test(fbsched-launch fbsched-launch 0
  "domain 113 \\(from --domain\\), && fbsched-executor .* --policy open .*--dds-domain 113"
  ${_deployment} -- --dry-run --domain=113 --set=policy=open)
foreach(c plant executor scheduler logger)
  fbsched_cli_test(fbsched-${c} fbsched-${c} 1 "${_missing}" -- --scenario=@TMP@/none.yaml)
endforeach()
fbsched_cli_test(fbsched-fuzzy-table fbsched-fuzzy-table 0 "wrote @TMP@/t.txt"
  paper -- --out=@TMP@/t.txt)
fbsched_cli_test(fbsched-fuzzy-search fbsched-fuzzy-search 2 "--stage: unknown stage 'x'"
  -- --stage=x)
# A bad real-time option is refused before anything starts (exit 2, naming it and its range).
fbsched_cli_test(fbsched-executor.actuation-lead fbsched-executor 2
  "^fbsched-executor: --actuation-lead: 2 is outside \\[0.000000, 1.000000\\]$"
  -- --scenario=${_scenario} --mode=realtime --actuation-lead=2)
