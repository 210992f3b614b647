#!/usr/bin/env bash
# The kill test in full (docs/reliability.md): tests/faults/faults.py kill with 50 SIGKILLs at
# seeded random moments for each command (run, prepare, penetrate, study), every result held to the
# uninterrupted one. CI runs the same harness with a few kills a command (tests/faults). Writes
# the summary to bench/results/$QS_MACHINE/kill_anywhere.md (QS_MACHINE: bench/results_dir.sh).
# usage: bench/kill_anywhere.sh [KILLS] [SEED]
set -euo pipefail
source "$(dirname "$0")/results_dir.sh"
kills=${1:-50}
seed=${2:-15}
"$root/scripts/build.sh" >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
start=$(date +%s)
report=$(/usr/bin/python3 "$root/tests/faults/faults.py" kill --quicksand "$root/build/quicksand" \
  --source "$root" --work "$work/kill" --commands run,prepare,penetrate,study --kills "$kills" --seed "$seed")
{
  echo "# Kill anywhere: $kills SIGKILLs a command"
  echo
  echo "Command: \`bench/kill_anywhere.sh $kills $seed\` (commit $(git -C "$root" rev-parse --short HEAD),"
  echo "$(date -u +%F), $(( $(date +%s) - start )) s wall)."
  echo
  echo "$report" | sed 's/^/- /'
} >"$out/kill_anywhere.md"
cat "$out/kill_anywhere.md"
