// Errors in what the user gave us: a scene file, a --set override, a particle file, a checkpoint.
// Each carries one line of text that names where (file:line:column, or the key) and what was
// expected; the command prints it and exits non-zero.
#pragma once

#include <span>
#include <stdexcept>
#include <string>
#include <string_view>

#include "text/message.h"

namespace qs::io {

// The message is kept to one line: control characters (from user text quoted in it) are escaped.
class InputError : public std::runtime_error {
 public:
  explicit InputError(const std::string& message) : std::runtime_error(text::one_line(message)) {}
};

// Edit distance (Levenshtein) between two keys, for "did you mean" suggestions.
int edit_distance(std::string_view a, std::string_view b);

// The candidate closest to `word` when it is close enough to be a likely typo, else empty.
std::string closest_match(std::string_view word, std::span<const std::string> candidates);

// "did you mean 'x'?" or "expected one of: a, b, c".
std::string suggest(std::string_view word, std::span<const std::string> candidates);

}  // namespace qs::io
