# The study's analysis (docs/analysis.md): fits on synthetic data of known parameters, the tables,
# and the whole report pipeline end to end (qs_analyze, then scripts/plot_study.py).
add_executable(qs_study_tests
  analysis_test.cpp
  fits_test.cpp
  runs_table_test.cpp
)
target_link_libraries(qs_study_tests PRIVATE qs_study GTest::gtest_main)
gtest_discover_tests(qs_study_tests DISCOVERY_TIMEOUT 60)

