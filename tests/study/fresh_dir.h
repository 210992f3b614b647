// An empty scratch folder for a test of the study runner, under the system's temporary folder.
#pragma once

#include <filesystem>
#include <string>

namespace qs::study::test {

inline std::filesystem::path fresh_dir(const std::string& prefix, const std::string& name) {
  const std::filesystem::path d = std::filesystem::temp_directory_path() / (prefix + name);
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace qs::study::test
