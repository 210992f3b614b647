// What built this binary, for --version and the manifest. Baked in at configure time.
#pragma once

#include "text/json.h"

namespace qs::io {

const char* project_version();  // "0.1.0"
const char* git_revision();     // short SHA, "+dirty" when the tree had changes, or "unknown"
const char* build_type();       // CMAKE_BUILD_TYPE
const char* compiler();         // "GNU 12.2.0"
const char* build_flags();      // compile options and CMAKE_CXX_FLAGS

// All of them as the manifest's "quicksand" object: version, git_revision, build_type, compiler,
// build_flags.
text::Json build_info_json();

}  // namespace qs::io
