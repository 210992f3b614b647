// Locale-independent number <-> text conversions shared by every reader and writer of the project
// (scene and particle files, CSV tables, checkpoints' text, VTK). Doubles are written in the
// shortest form that reads back to the same bits (std::to_chars), so every text output is
// deterministic and loses nothing. JSON numbers are written by text/json.h.
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace qs::text {

// Appends the shortest round-trip text of x ("nan", "inf", "-inf" for non-finite values).
void append_number(std::string& out, double x);
void append_number(std::string& out, std::int64_t x);
void append_number(std::string& out, std::uint64_t x);
inline void append_number(std::string& out, int x) {
  append_number(out, std::int64_t{x});
}
std::string format_number(double x);

// Parses the whole of `text` as a double (no leading/trailing junk), or nothing.
std::optional<double> parse_double(std::string_view text);
std::optional<std::int64_t> parse_int(std::string_view text);

}  // namespace qs::text
