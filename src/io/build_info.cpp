#include "io/build_info.h"

#ifndef QS_PROJECT_VERSION
#define QS_PROJECT_VERSION "unknown"
#endif
#ifndef QS_GIT_REVISION
#define QS_GIT_REVISION "unknown"
#endif
#ifndef QS_BUILD_TYPE
#define QS_BUILD_TYPE "unknown"
#endif
#ifndef QS_COMPILER
#define QS_COMPILER "unknown"
#endif
#ifndef QS_BUILD_FLAGS
#define QS_BUILD_FLAGS "unknown"
#endif

namespace qs::io {

const char* project_version() {
  return QS_PROJECT_VERSION;
}
const char* git_revision() {
  return QS_GIT_REVISION;
}
const char* build_type() {
  return QS_BUILD_TYPE;
}
const char* compiler() {
  return QS_COMPILER;
}
const char* build_flags() {
  return QS_BUILD_FLAGS;
}

text::Json build_info_json() {
  return {{"version", project_version()},
          {"git_revision", git_revision()},
          {"build_type", build_type()},
          {"compiler", compiler()},
          {"build_flags", build_flags()}};
}

}  // namespace qs::io
