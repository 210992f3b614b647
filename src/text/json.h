// The one JSON writer of the project (docs/decisions/0009-json-writer.md): every JSON file the
// commands write (manifest.json, summary.json, seeds.json, parameters.json, the study's
// summaries) is built as a Json value and written by write_json_file, so they all follow the same
// rules:
// - keys keep the order in which they were added;
// - integers are written as integers, doubles in a form that reads back to the same bits;
// - a double that is not finite (NaN, +-infinity) is written as null: JSON has no number for it;
// - booleans are true or false;
// - strings are escaped by the JSON rules; bytes that are not UTF-8 (a file name in another
//   encoding) become U+FFFD, so that the file stays valid JSON.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace qs::text {

// A JSON value whose objects keep their keys in insertion order.
using Json = nlohmann::ordered_json;

// A value that may be missing: null when it is.
template <class T>
Json json_or_null(const std::optional<T>& x) {
  return x ? Json(*x) : Json();
}

// The document as text: two-space indents, one value per line, a final line break.
std::string json_text(const Json& value);

// Writes json_text(value) to `path` atomically (text/files.h). Throws std::runtime_error.
void write_json_file(const std::filesystem::path& path, const Json& value);

// Parses a whole document strictly by RFC 8259: NaN, Infinity, comments and trailing commas are
// errors. Throws std::runtime_error naming `source`, the place and the reason.
Json parse_json(std::string_view text, const std::string& source);

}  // namespace qs::text
