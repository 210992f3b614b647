// The atomic file write under its io name, for the io files that still include this header
// (checkpoint.cpp). The helper itself is text/files.h; new code includes that.
#pragma once

#include "text/files.h"

namespace qs::io {

using text::write_file_atomic;

}  // namespace qs::io
