#!/usr/bin/env bash
# Runs quicksand's settle2d benchmark (bench/settle2d.cpp) on ../shared/bench/settle2d_jitter_N.txt
# for the given N and solver tolerances, and appends one Markdown row per run to
# bench/results/<machine>/settle2d.md. Usage: bench/run_settle.sh "1000 4000" "1e-3 1e-4" [dt]
set -euo pipefail
source "$(dirname "$0")/results_dir.sh"
sizes=${1:-"1000 4000"}
tolerances=${2:-"1e-3 1e-4"}
dt=${3:-0.01}
shared=${QS_SHARED:-$root/../shared}
"$root/scripts/build.sh" >/dev/null
table=$out/settle2d.md
if [ ! -f "$table" ]; then
  {
    echo "# settle2d_jitter, T = 30, dt = $dt, one core ($(nproc) on the machine), $(date -u +%F)"
    echo
    echo "Command: \`bench/run_settle.sh \"$sizes\" \"$tolerances\" $dt\` (commit $(git -C "$root" rev-parse --short HEAD))."
    echo
    echo "| N | tolerance | loop s | sweeps/step | steps capped | contact updates/s | max overlap / r_mean | floor force / weight | final KE |"
    echo "|---|---|---|---|---|---|---|---|---|"
  } >"$table"
fi
for n in $sizes; do
  for tol in $tolerances; do
    log=$("$root/build/bench/qs_settle2d" "$shared/bench/settle2d_jitter_$n.txt" --T 30 --dt "$dt" --tol "$tol")
    get() { echo "$log" | awk -v k="$1" '$1 == k {print $2}'; }
    echo "| $n | $tol | $(get loop_seconds) | $(get sweeps_per_step) | $(get steps_capped) | $(get contact_updates_per_second) | $(get max_overlap_over_mean_radius) | $(get floor_force_over_weight) | $(get kinetic_energy) |" | tee -a "$table"
  done
done
