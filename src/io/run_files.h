// The names of the files of a run folder that `run`, the experiments, the study and the viewer
// share (docs/scene-format.md, "Output folder"; docs/experiment-runs.md).
#pragma once

namespace qs::io {

inline constexpr const char* checkpoint_file = "checkpoint.qsc";
inline constexpr const char* manifest_file = "manifest.json";
inline constexpr const char* series_file = "series.csv";

}  // namespace qs::io
