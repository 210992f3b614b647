#!/usr/bin/env bash
# The main job: installs what is missing, builds, and reproduces the paper's study with the quick
# preset (`quicksand reproduce`: samples, penetration runs on all cores, fits, figures and the
# report out/reproduce_quick/report/index.html; under 30 minutes on two cores). Run again after
# an interruption: it resumes. Extra arguments go to `quicksand` instead.
# The build shows its progress on stderr; a user's first build treats warnings as warnings.
set -euo pipefail
root=$(cd "$(dirname "$0")" && pwd)
"$root/scripts/build.sh" --user >&2
if [ $# -eq 0 ]; then
  set -- reproduce --preset quick --out "$root/out/reproduce_quick"
fi
exec "$root/build/quicksand" "$@"
