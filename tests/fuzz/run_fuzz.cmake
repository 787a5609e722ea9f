# Runs the parser fuzzer for SECONDS on a corpus seeded from the examples and the bad-input corpora (JSON
# and irregularity CSV files);
# fails on any finding (libFuzzer's exit status is non-zero on a crash, timeout, leak or sanitizer report).
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/corpus)
file(GLOB seeds ${SOURCE_DIR}/examples/*.json ${SOURCE_DIR}/tests/campaigns/bad/*.json ${SOURCE_DIR}/tests/models/bad/*.json
     ${SOURCE_DIR}/tests/models/bad/*.csv)
file(COPY ${seeds} DESTINATION ${WORK_DIR}/corpus)
execute_process(COMMAND ${FUZZER} -max_total_time=${SECONDS} -timeout=120 -rss_limit_mb=2048 -max_len=65536
                        -print_final_stats=1 -artifact_prefix=${WORK_DIR}/ -dict=${SOURCE_DIR}/tests/fuzz/json.dict
                        ${WORK_DIR}/corpus
                WORKING_DIRECTORY ${WORK_DIR} RESULT_VARIABLE status OUTPUT_VARIABLE out ERROR_VARIABLE err)
file(WRITE ${WORK_DIR}/fuzz.log "${out}${err}")
string(REGEX MATCH "stat::number_of_executed_units: *[0-9]+" execs "${err}")
message(STATUS "fuzz_parsers: ${SECONDS} s, ${execs} (log: ${WORK_DIR}/fuzz.log)")
if(NOT status EQUAL 0)
  message(FATAL_ERROR "fuzz_parsers found something (status ${status}):\n${err}")
endif()
