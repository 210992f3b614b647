#!/usr/bin/env bash
# Configures and builds quicksand into build/ (Release), installing missing Debian packages first.
#   scripts/build.sh [cmake -D options]          the developer's build (test.sh): the developer's
#                                                packages, the tests, warnings are errors
#   scripts/build.sh --user [cmake -D options]   a user's build (run.sh): the user's packages; a
#                                                new build folder gets no tests and no warnings
#                                                as errors, an existing one keeps its settings
# Ninja shows its progress: one updating line on a terminal, [n/N] lines in a log.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
options=()
if [ "${1:-}" = "--user" ]; then
  shift
  "$root/scripts/install-deps.sh"
  if [ ! -f "$root/build/CMakeCache.txt" ]; then
    options=(-DQS_WERROR=OFF -DQS_BUILD_TESTS=OFF -DQS_BUILD_BENCH=OFF)
  fi
else
  "$root/scripts/install-deps.sh" --dev
  options=(-DQS_WERROR=ON -DQS_BUILD_TESTS=ON)
fi
jobs=$(nproc 2>/dev/null || echo 2)
echo "build: configuring build/ (Release)" >&2
cmake -S "$root" -B "$root/build" -G Ninja -DCMAKE_BUILD_TYPE=Release "${options[@]}" "$@" \
  >/dev/null
echo "build: compiling with $jobs jobs (the first build takes a few minutes)" >&2
cmake --build "$root/build" -j "$jobs"
