# qs_study: the analysis of a study's runs, its fits and the report tables (docs/analysis.md).
# Standard library only: it reads the tables the study writes and knows nothing of the engine.
add_library(qs_study
  analysis.cpp
  fits.cpp
  report.cpp
  runs_table.cpp
)
target_include_directories(qs_study PUBLIC ${PROJECT_SOURCE_DIR}/src)
