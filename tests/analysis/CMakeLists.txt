# The study's analysis (docs/analysis.md): fits on synthetic data of known parameters, the tables,
# and the whole report pipeline end to end (qs_analyze, then scripts/plot_study.py).
add_executable(qs_analysis_tests
  analysis_test.cpp
  extras_test.cpp
  fits_test.cpp
  runs_table_test.cpp
)
target_link_libraries(qs_analysis_tests PRIVATE qs_analysis GTest::gtest_main)
gtest_discover_tests(qs_analysis_tests DISCOVERY_TIMEOUT 60)

# Debian's matplotlib, run by /usr/bin/python3 (docs/decisions/0007-plotting-with-matplotlib.md;
# scripts/install-deps.sh installs it). Without it this test fails, loudly, by design.
add_test(NAME study_report_end_to_end
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/end_to_end.py
    --analyze $<TARGET_FILE:qs_analyze>
    --plot ${PROJECT_SOURCE_DIR}/scripts/plot_study.py
    --work ${CMAKE_CURRENT_BINARY_DIR}/end_to_end)
set_tests_properties(study_report_end_to_end PROPERTIES TIMEOUT 300)
