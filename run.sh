#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs quicksand with its embedded defaults.
# Extra arguments go to `quicksand` (default: `demo --out out/demo`).
set -euo pipefail
root=$(cd "$(dirname "$0")" && pwd)
"$root/scripts/build.sh" >/dev/null
if [ $# -eq 0 ]; then set -- demo --out "$root/out/demo"; fi
exec "$root/build/quicksand" "$@"
