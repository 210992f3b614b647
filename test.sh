#!/usr/bin/env bash
# Installs what is missing (the developer's packages too), builds with warnings as errors, and runs
# the whole test suite with CTest: C++, Python (pytest), the viewer in headless Chromium and the
# install test.
set -euo pipefail
root=$(cd "$(dirname "$0")" && pwd)
"$root/scripts/build.sh"
jobs=$(nproc 2>/dev/null || echo 2)
ctest --test-dir "$root/build" --output-on-failure -j "$jobs"
