// The study file of `quicksand study` (docs/study.md): [study] (the grid), [penetration], and the
// preparation tables of a PREP file ([deposition], [material], [settling], [solver], [tuning]).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "qs/study/study.h"

namespace quicksand {

qs::study::StudySpec parse_study_spec(const std::string& text, const std::filesystem::path& file,
                                      const std::vector<std::string>& overrides);
qs::study::StudySpec load_study_spec(const std::filesystem::path& file,
                                     const std::vector<std::string>& overrides);

}  // namespace quicksand
