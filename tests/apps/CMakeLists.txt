# Tests of the quicksand command: they run the built binary as a user would.
add_executable(qs_apps_tests
  cli_test.cpp
  commands_cli_test.cpp
  experiments_cli_test.cpp
  faults_cli_test.cpp
  json_outputs_test.cpp
  resume_test.cpp
)
target_compile_definitions(qs_apps_tests PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  QS_BINARY="$<TARGET_FILE:quicksand>")
target_link_libraries(qs_apps_tests PRIVATE qs_io GTest::gtest_main)  # io: reads frames back
add_dependencies(qs_apps_tests quicksand)
gtest_discover_tests(qs_apps_tests DISCOVERY_TIMEOUT 60)
# Hostile path names for every command: tests/faults (faults_hostile_paths).

# The experiments' runs: each test runs several penetrations, pull-outs or shears, ten times
# slower under the sanitizers, so labelled slow (the ASan pass of .ci/run leaves them out).
add_executable(qs_apps_run_tests experiments_runs_test.cpp)
target_compile_definitions(qs_apps_run_tests PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  QS_BINARY="$<TARGET_FILE:quicksand>")
target_link_libraries(qs_apps_run_tests PRIVATE qs_io GTest::gtest_main)
add_dependencies(qs_apps_run_tests quicksand)
gtest_discover_tests(qs_apps_run_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS slow TIMEOUT 300)

# Unit tests of the command's own code (its library).
add_executable(qs_apps_unit_tests run_progress_test.cpp)
target_compile_definitions(qs_apps_unit_tests PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(qs_apps_unit_tests PRIVATE quicksand_app GTest::gtest_main)
gtest_discover_tests(qs_apps_unit_tests DISCOVERY_TIMEOUT 60)

# The run viewer in headless Chromium (Debian's chromium, scripts/install-deps.sh --dev): skipped,
# with a message, where there is none. Keeps its screenshot in viewer/viewer_screenshot.png here.
add_test(NAME viewer_in_chromium
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/viewer_browser_test.py
    --quicksand $<TARGET_FILE:quicksand> --work ${CMAKE_CURRENT_BINARY_DIR}/viewer
    --source ${PROJECT_SOURCE_DIR})
set_tests_properties(viewer_in_chromium PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300 LABELS slow)
