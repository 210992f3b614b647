#include "text/json.h"

#include <stdexcept>

#include "text/files.h"

namespace qs::text {

std::string json_text(const Json& value) {
  // nlohmann-json writes a non-finite double as null and a finite one with the digits that read
  // back to the same double (Grisu2, at most 17); `replace` turns bytes that are not UTF-8 into
  // U+FFFD instead of throwing.
  return value.dump(2, ' ', false, Json::error_handler_t::replace) + "\n";
}

void write_json_file(const std::filesystem::path& path, const Json& value) {
  write_file_atomic(path, json_text(value));
}

Json parse_json(std::string_view text, const std::string& source) {
  try {
    return Json::parse(text);
  } catch (const Json::exception& e) {
    // parse_error, and out_of_range for a number beyond a double (1e999): both are bad input.
    throw std::runtime_error(source + ": not valid JSON: " + e.what());
  }
}

}  // namespace qs::text
