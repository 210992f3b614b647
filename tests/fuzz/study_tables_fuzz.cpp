// libFuzzer target: what a study reads back when it resumes or is analysed (docs/study.md):
// runs.csv and samples.csv (whole tables), a task's run.row and sample.row (one row under the
// study's header) and a task's COMPLETE marker. Each gives records, a TableError or InputError
// naming the line, or (the marker) a yes or no; never a crash or a hang.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <string_view>

#include "analysis/runs_table.h"
#include "qs/study/sweep.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  namespace analysis = qs::analysis;
  try {
    analysis::parse_runs_csv(text, "runs.csv");
  } catch (const std::runtime_error&) {
  }
  try {
    analysis::parse_samples_csv(text, "samples.csv");
  } catch (const std::runtime_error&) {
  }
  try {
    analysis::parse_runs_csv(analysis::runs_csv_header() + std::string(text), "run.row");
  } catch (const std::runtime_error&) {
  }
  try {
    analysis::parse_samples_csv(analysis::samples_csv_header() + std::string(text), "sample.row");
  } catch (const std::runtime_error&) {
  }
  if (qs::study::is_task_marker(text) != (text == qs::study::task_marker_text)) __builtin_trap();
  return 0;
}
