# Tests of the quicksand command: they run the built binary as a user would.
add_executable(qs_apps_tests
  cli_test.cpp
  json_outputs_test.cpp
  resume_test.cpp
)
target_compile_definitions(qs_apps_tests PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  QS_BINARY="$<TARGET_FILE:quicksand>")
target_link_libraries(qs_apps_tests PRIVATE qs_text GTest::gtest_main)
add_dependencies(qs_apps_tests quicksand)
gtest_discover_tests(qs_apps_tests DISCOVERY_TIMEOUT 60)
add_test(NAME HostileStudyPath
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/hostile_study_path_test.sh $<TARGET_FILE:quicksand>
          ${PROJECT_SOURCE_DIR}/tests/study/tiny_study.toml)

# Unit tests of the command's own code (its library).
add_executable(qs_apps_unit_tests run_progress_test.cpp)
target_compile_definitions(qs_apps_unit_tests PRIVATE QS_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_libraries(qs_apps_unit_tests PRIVATE quicksand_app GTest::gtest_main)
gtest_discover_tests(qs_apps_unit_tests DISCOVERY_TIMEOUT 60)
