// Messages for the terminal: an error is one line, whatever it quotes (a path with a line break in
// it), so that a script reading the last line of stderr reads all of it (docs/reliability.md).
#pragma once

#include <string>
#include <string_view>

namespace qs::text {

// `text` with line breaks written as \n and \r, tabs as spaces and other control bytes as '?'.
std::string one_line(std::string_view text);

}  // namespace qs::text
