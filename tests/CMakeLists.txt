find_package(Catch2 2 REQUIRED)
find_package(SQLite3 REQUIRED)  # tests that read a run's store directly
include(Catch)

# One test program per library folder: tests/<lib>/*.cpp -> tests_<lib>.
# A library's tests link only that library (and what it links), so a test cannot hide an upward dependency.
add_library(viaduct_catch_main OBJECT catch_main.cpp)
target_link_libraries(viaduct_catch_main PUBLIC Catch2::Catch2)

function(viaduct_add_tests lib)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${lib}/*.cpp)
  if(VIADUCT_SANITIZE)
    # It replaces malloc to count allocations; the sanitizers' runtime owns malloc (ASan aborts at start).
    list(FILTER sources EXCLUDE REGEX "test_allocation\\.cpp$")
  endif()
  if(NOT sources)
    return()
  endif()
  add_executable(tests_${lib} ${sources} $<TARGET_OBJECTS:viaduct_catch_main>)
  # A unity build (CMAKE_UNITY_BUILD, CI's sanitizer stage) joins the libraries' files only: test files each
  # keep their own file-local helpers under the same names.
  set_target_properties(tests_${lib} PROPERTIES UNITY_BUILD OFF)
  target_link_libraries(tests_${lib} PRIVATE viaduct_${lib} Catch2::Catch2 ${ARGN})
  target_compile_definitions(tests_${lib} PRIVATE VIADUCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  catch_discover_tests(tests_${lib} TEST_PREFIX "${lib}: " EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600)
endfunction()

viaduct_add_tests(input)
# The engine's tests read many of their models as MODEL.json: they link the layer that parses it
# (model_file/ sits above engine/, which cannot include it: .ci/check_includes.py).
viaduct_add_tests(engine viaduct_model_file)
viaduct_add_tests(model_file)
viaduct_add_tests(psd)
viaduct_add_tests(eurocode)
viaduct_add_tests(campaigns)
if(TARGET tests_campaigns)
  # The kill-and-resume and command-line tests run the built program.
  target_compile_definitions(tests_campaigns PRIVATE VIADUCT_EXE="$<TARGET_FILE:viaduct>")
  add_dependencies(tests_campaigns viaduct)
endif()
viaduct_add_tests(reports)
if(TARGET tests_reports)
  # The report tests run the built program on a real campaign (examples/smoke.json) and keep the report,
  # its figures and the PDF's first pages as PNG in VIADUCT_REPORT_TEST_DIR (CI artefacts).
  target_compile_definitions(tests_reports PRIVATE VIADUCT_EXE="$<TARGET_FILE:viaduct>"
                                                   VIADUCT_REPORT_TEST_DIR="${CMAKE_BINARY_DIR}/test-output/reports")
  target_link_libraries(tests_reports PRIVATE SQLite::SQLite3)  # the report-against-store test reads the store
  add_dependencies(tests_reports viaduct)
endif()
# The HTML that people read, in a real browser (issue 41 item 4, docs/reports.md "Tests"): report.html of a
# real run and verification.html opened in headless Chromium (Debian's chromium, driven by
# tests/reports/browser_check.mjs with Debian's nodejs): no console error, no failed request, every figure
# loaded, the headings, the printed PDF's page count, no blank page, no word cut off at the margin; and the
# check's own self-test on a page broken on purpose. A missing node or chromium fails them, naming the
# package (CI installs debian-packages.txt).
function(viaduct_browser_test page name)
  add_test(NAME "reports: ${name}" COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/reports/browser_test.sh ${page} $<TARGET_FILE:viaduct>
                                           ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/test-output/browser/${page})
  set_tests_properties("reports: ${name}" PROPERTIES TIMEOUT 240 LABELS browser)
endfunction()
viaduct_browser_test(report "report.html of a real run in headless Chromium: no console error, every figure loaded, printed pages")
viaduct_browser_test(verification "verification.html in headless Chromium: no console error, every figure loaded, printed pages")
viaduct_browser_test(line "line_report.html of a line of three bridges in headless Chromium: the utilisation figure, the table, printed pages")
viaduct_browser_test(self-test "the browser check catches a broken page (console error, failed request, image, heading, blank page)")

# Command-line tests: run the built `viaduct` program on example files.
file(GLOB app_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cpp)
if(app_test_sources)
  add_executable(tests_apps ${app_test_sources} $<TARGET_OBJECTS:viaduct_catch_main>)
  target_link_libraries(tests_apps PRIVATE Catch2::Catch2 nlohmann_json::nlohmann_json)
  target_compile_definitions(tests_apps PRIVATE VIADUCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                                VIADUCT_EXE="$<TARGET_FILE:viaduct>")
  add_dependencies(tests_apps viaduct)
  catch_discover_tests(tests_apps TEST_PREFIX "apps: " EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600)
  # docs/tutorial.md's commands, run as written (issue 19): the newcomer's path cannot drift.
  add_test(NAME "apps: the tutorial's commands run as docs/tutorial.md says"
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/apps/tutorial.sh $<TARGET_FILE:viaduct> ${PROJECT_SOURCE_DIR}/docs/tutorial.md
                   ${CMAKE_BINARY_DIR}/test-output/tutorial)
  set_tests_properties("apps: the tutorial's commands run as docs/tutorial.md says" PROPERTIES TIMEOUT 600)
endif()

# Verification suite (issue 11): every case of `viaduct verify` is a test; [slow] cases are not in the default
# ctest run (build/tests/tests_verification "[slow]" runs them).
file(GLOB verification_test_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/verification/*.cpp)
if(verification_test_sources)
  add_executable(tests_verification ${verification_test_sources} $<TARGET_OBJECTS:viaduct_catch_main>)
  target_link_libraries(tests_verification PRIVATE viaduct_verification Catch2::Catch2)
  target_compile_definitions(tests_verification PRIVATE VIADUCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                             VIADUCT_EXE="$<TARGET_FILE:viaduct>"
                             VIADUCT_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output/verification")
  file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-output/verification)
  add_dependencies(tests_verification viaduct)
  catch_discover_tests(tests_verification TEST_SPEC "~[slow]" TEST_PREFIX "verification: " EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600)
endif()

# MPI (issue 9): `mpirun -np N viaduct run` against the single-process run. Only in an MPI build
# (-DVIADUCT_WITH_MPI=ON); the shard and merge tests are in tests/campaigns and run in every build.
if(VIADUCT_WITH_MPI)
  add_executable(tests_mpi mpi/test_mpi.cpp $<TARGET_OBJECTS:viaduct_catch_main>)
  target_link_libraries(tests_mpi PRIVATE Catch2::Catch2 nlohmann_json::nlohmann_json SQLite::SQLite3)
  target_compile_definitions(tests_mpi PRIVATE VIADUCT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" VIADUCT_EXE="$<TARGET_FILE:viaduct>"
                                               VIADUCT_MPIEXEC="${MPIEXEC_EXECUTABLE}")
  set_target_properties(tests_mpi PROPERTIES UNITY_BUILD OFF)  # as the other test programs
  add_dependencies(tests_mpi viaduct)
  catch_discover_tests(tests_mpi TEST_PREFIX "mpi: " EXTRA_ARGS --warn NoTests PROPERTIES TIMEOUT 600)
endif()

# Architecture (docs/architecture.md): every library's #include lines point down the layers; the check's
# self-test breaks a rule on purpose and must see it caught.
add_test(NAME "layers: every #include points down the layers of docs/architecture.md"
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/.ci/check_includes.py ${PROJECT_SOURCE_DIR})
add_test(NAME "layers: the include check catches a rule broken on purpose"
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/.ci/check_includes.py --self-test)
