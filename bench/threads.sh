#!/usr/bin/env bash
# Thread speedup of the threaded kernels (bench/README.md): qs_settle2d on the reference pile
# settle2d_jitter_N (../shared/bench) with a threaded kernel (`colored`, or `domains` with
# --kernel domains) at 1 and 2 threads, for one or two builds side by side (e.g. a baseline and a
# candidate), REPS times in turn. Reports the median wall time of the loop and its spread
# (min-max), the speedup of 2 threads over 1, and checks that 1 and 2 threads give the same final
# state (the same kinetic energy, printed to 4 digits, and the same sweeps a step). Writes
# bench/results/$QS_MACHINE/threads.md, or threads_KERNEL.md for another kernel than `colored`
# (QS_MACHINE: bench/results_dir.sh).
# usage: bench/threads.sh [--sizes "4000 16000"] [--T "5 2"] [--reps 3] [--kernel colored]
#                         [NAME=BUILD_DIR ...]
#   (default: now=build; BUILD_DIR holds bench/qs_settle2d)
set -euo pipefail
source "$(dirname "$0")/results_dir.sh"
sizes="4000 16000"
times="5 2"
reps=3
kernel=colored
builds=()
while [ $# -gt 0 ]; do
  case $1 in
    --sizes) sizes=$2; shift 2 ;;
    --T) times=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --kernel) kernel=$2; shift 2 ;;
    *=*) builds+=("$1"); shift ;;
    *) echo "threads.sh: unknown argument '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
done
[ ${#builds[@]} -gt 0 ] || builds=("now=$root/build")
shared=${QS_SHARED:-$root/../shared}
read -r -a size_list <<<"$sizes"
read -r -a time_list <<<"$times"
[ ${#size_list[@]} -eq ${#time_list[@]} ] || { echo "threads.sh: --sizes and --T differ in length" >&2; exit 2; }
table=$out/threads.md
[ "$kernel" = colored ] || table=$out/threads_$kernel.md
log=$(mktemp)
trap 'rm -f "$log"' EXIT
for rep in $(seq "$reps"); do
  for k in "${!size_list[@]}"; do
    n=${size_list[$k]}
    t=${time_list[$k]}
    for b in "${builds[@]}"; do
      name=${b%%=*}
      dir=${b#*=}
      for threads in 1 2; do
        res=$("$dir/bench/qs_settle2d" "$shared/bench/settle2d_jitter_$n.txt" --T "$t" --kernel "$kernel" \
          --threads "$threads")
        get() { echo "$res" | awk -v k="$1" '$1 == k {print $2}'; }
        echo "$name $n $t $threads $rep $(get loop_seconds) $(get sweeps_per_step) $(get kinetic_energy) $(cut -d' ' -f1 /proc/loadavg)" | tee -a "$log"
      done
    done
  done
done
/usr/bin/python3 - "$log" "$table" "bench/threads.sh --sizes \"$sizes\" --T \"$times\" --reps $reps --kernel $kernel ${builds[*]}" \
  "$(git -C "$root" rev-parse --short HEAD)" "$kernel" <<'PY'
import statistics, sys
rows = [l.split() for l in open(sys.argv[1]) if l.strip()]
out, command, commit, kernel = sys.argv[2], sys.argv[3], sys.argv[4], sys.argv[5]
groups = {}
for name, n, t, threads, rep, wall, sweeps, ke, load in rows:
    groups.setdefault((name, int(n), t), {}).setdefault(int(threads), []).append(
        (float(wall), sweeps, ke, float(load)))
with open(out, "w") as f:
    f.write("# Thread speedup: settle2d_jitter_N, kernel %s, 1 and 2 threads\n\n" % kernel)
    f.write("Command: `%s` (run from commit %s). Wall time of the loop, median (min-max) of the "
            "repetitions; the builds run in turn, so they share the machine's load alike.\n\n"
            % (command, commit))
    f.write("| build | N | T | 1 thread s | 2 threads s | speedup | same result | load |\n")
    f.write("|---|---|---|---|---|---|---|---|\n")
    for (name, n, t), by in sorted(groups.items(), key=lambda g: (g[0][1], g[0][0])):
        one = [w for w, *_ in by[1]]
        two = [w for w, *_ in by[2]]
        same = all(r[1:3] == by[1][0][1:3] for r in by[1] + by[2])
        loads = [r[3] for r in by[1] + by[2]]
        f.write("| %s | %d | %s | %.2f (%.2f-%.2f) | %.2f (%.2f-%.2f) | %.2f | %s | %.1f-%.1f |\n" % (
            name, n, t, statistics.median(one), min(one), max(one), statistics.median(two),
            min(two), max(two), statistics.median(one) / statistics.median(two),
            "yes" if same else "NO", min(loads), max(loads)))
print(open(out).read())
PY
