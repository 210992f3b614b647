# qs_analyze RUNS.csv --out REPORT_DIR (docs/analysis.md).
add_executable(qs_analyze main.cpp)
target_link_libraries(qs_analyze PRIVATE qs_analysis)
# build/qs_analyze, beside build/quicksand.
set_target_properties(qs_analyze PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
