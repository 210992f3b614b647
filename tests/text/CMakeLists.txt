# The text helpers (src/text/): numbers, the CSV rule, the JSON writer and the file helpers.
add_executable(qs_text_tests
  csv_test.cpp
  files_test.cpp
  json_test.cpp
)
target_link_libraries(qs_text_tests PRIVATE qs_text GTest::gtest_main)
gtest_discover_tests(qs_text_tests DISCOVERY_TIMEOUT 60)
