// What the libFuzzer targets share: the fuzzer's bytes made into the inputs a reader takes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace qs::fuzz {

// A document and its --set overrides: lines starting with "--set " are overrides, the rest is the
// document.
struct DocumentWithOverrides {
  std::string document;
  std::vector<std::string> overrides;
};

inline DocumentWithOverrides split_overrides(std::string_view text) {
  DocumentWithOverrides out;
  std::size_t at = 0;
  while (at < text.size()) {
    std::size_t end = text.find('\n', at);
    if (end == std::string_view::npos) end = text.size();
    const std::string_view line = text.substr(at, end - at);
    if (line.starts_with("--set ")) {
      out.overrides.emplace_back(line.substr(6));
    } else {
      out.document.append(line);
      out.document += '\n';
    }
    at = end + 1;
  }
  return out;
}

}  // namespace qs::fuzz
