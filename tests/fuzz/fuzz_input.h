// What the libFuzzer targets share: the fuzzer's bytes made into the inputs a reader takes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "io/checkpoint.h"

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

// `payload` in a valid checkpoint header and checksum (io/checkpoint.h), so that the fuzzer
// reaches the decoder rather than the checksum test.
inline std::string checkpoint_file(std::string_view payload) {
  auto put = [](std::string& out, std::uint64_t v, int bytes) {
    for (int k = 0; k < bytes; ++k)
      out += static_cast<char>((v >> (8 * k)) & 0xffu);
  };
  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const char c : payload) {
    h ^= static_cast<unsigned char>(c);
    h *= 0x100000001b3ULL;
  }
  std::string file = "QSCHECK\n";
  put(file, io::checkpoint_version, 4);
  put(file, 0, 4);
  put(file, payload.size(), 8);
  file += payload;
  put(file, h, 8);
  return file;
}

}  // namespace qs::fuzz
