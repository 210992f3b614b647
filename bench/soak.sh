#!/usr/bin/env bash
# Soak (docs/reliability.md): a settled cohesive sample held for 10^6 steps by bench/soak.cpp
# (qs_soak), sampled every 10^4 steps. Writes the samples to bench/results/$QS_MACHINE/soak.csv and
# the verdicts (drift below 1e-9 <r>, no growth of the kinetic energy, no bond broken, flat
# resident memory) with the command to soak.md (QS_MACHINE: bench/results_dir.sh). About a minute
# here (120 discs).
# usage: bench/soak.sh [STEPS] [EVERY]
set -euo pipefail
source "$(dirname "$0")/results_dir.sh"
steps=${1:-1000000}
every=${2:-10000}
"$root/scripts/build.sh" >/dev/null
log=$(mktemp)
trap 'rm -f "$log"' EXIT
start=$(date +%s)
set +e
"$root/build/bench/qs_soak" --steps "$steps" --every "$every" >"$log"
status=$?
set -e
grep -v '^#' "$log" >"$out/soak.csv"
{
  echo "# Soak: a settled cohesive sample, $steps steps"
  echo
  echo "Command: \`bench/soak.sh $steps $every\` (commit $(git -C "$root" rev-parse --short HEAD), $(date -u +%F),"
  echo "$(( $(date +%s) - start )) s wall). Samples every $every steps in soak.csv."
  echo
  sed -n 's/^# //p' "$log" | sed 's/^/- /'
  echo
  if [ "$status" -eq 0 ]; then echo "Every criterion holds."; else echo "A criterion FAILS (exit $status)."; fi
} >"$out/soak.md"
cat "$out/soak.md"
exit "$status"
