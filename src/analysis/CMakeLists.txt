# qs_analysis: the analysis of a study's runs, its fits and the report tables (docs/analysis.md).
# It reads the tables the study writes and knows nothing of the engine: it links the text and file
# helpers (qs_text) and nothing else of the project.
add_library(qs_analysis
  analysis.cpp
  extras.cpp
  fits.cpp
  report.cpp
  runs_table.cpp
)
target_include_directories(qs_analysis PUBLIC ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(qs_analysis PUBLIC qs_text)
