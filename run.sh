#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs an example scene through `quicksand run`
# (a 400-disc pile settling in a box, about 5 s). Extra arguments go to `quicksand` instead
# (default: `run examples/settling_pile.toml --out out/settling_pile --force`).
set -euo pipefail
root=$(cd "$(dirname "$0")" && pwd)
"$root/scripts/build.sh" >/dev/null
if [ $# -eq 0 ]; then
  set -- run "$root/examples/settling_pile.toml" --out "$root/out/settling_pile" --force
fi
exec "$root/build/quicksand" "$@"
