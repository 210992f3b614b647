// The number helpers under their io names, for the io files that still include this header
// (checkpoint.cpp, series.cpp). The helpers themselves are text/numbers.h; new code includes that.
#pragma once

#include "text/numbers.h"

namespace qs::io {

using text::append_number;
using text::format_number;
using text::parse_double;
using text::parse_int;

}  // namespace qs::io
