#!/usr/bin/env bash
# Runs qs_scaling (bench/scaling.cpp) for each kernel and writes bench/results/<machine>/scaling.csv,
# scaling.md and scaling.png (log-log time per step against N; matplotlib from Debian's python3).
# usage: bench/run_scaling.sh [SIZES=1000,4000,16000,64000,100000] [KERNELS="reference fast colored"]
set -euo pipefail
source "$(dirname "$0")/results_dir.sh"
sizes=${1:-1000,4000,16000,64000,100000}
kernels=${2:-"reference fast colored"}
cmake -S "$root" -B "$root/build-bench" -G Ninja -DCMAKE_BUILD_TYPE=Release -DQS_BUILD_TESTS=OFF >/dev/null
cmake --build "$root/build-bench" -j 2 --target qs_scaling >/dev/null
csv=$out/scaling.csv
echo "kernel,N,rows,solve_s_per_step,step_s_per_step,ns_per_visit,cpu_s_per_step,cpu_ns_per_visit,load1" >"$csv"
for k in $kernels; do
  "$root/build-bench/bench/qs_scaling" --sizes "$sizes" --steps 5 --sweeps 50 --kernel "$k" |
    awk -v k="$k" -v load="$(cut -d' ' -f1 /proc/loadavg)" '$1 ~ /^[0-9]+$/ {print k "," $1 "," $2 "," $3 "," $4 "," $5 "," $6 "," $7 "," load}' >>"$csv"
done
/usr/bin/python3 - "$csv" "$out" "bench/run_scaling.sh $sizes \"$kernels\"" "$(git -C "$root" rev-parse --short HEAD)" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
out, cmd, commit = sys.argv[2], sys.argv[3], sys.argv[4]
with open(out + "/scaling.md", "w") as f:
    f.write("# Cost per step against N: square lattice pile, 50 sweeps per step, one core\n\n")
    f.write("Command: `%s` (commit %s). Processor time of the whole step (broad phase included) is the\n"
            "robust figure on a shared machine; wall time of the solve alone is beside it.\n\n" % (cmd, commit))
    f.write("| kernel | N | rows | cpu s/step | cpu ns per row visit | wall solve s/step | load |\n|---|---|---|---|---|---|---|\n")
    for r in rows:
        f.write("| %s | %s | %s | %.4g | %.1f | %.4g | %s |\n" % (r["kernel"], r["N"], r["rows"],
                float(r["cpu_s_per_step"]), float(r["cpu_ns_per_visit"]), float(r["solve_s_per_step"]), r["load1"]))
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit(0)
fig, ax = plt.subplots(figsize=(6, 4.5))
for k in sorted({r["kernel"] for r in rows}):
    pts = [(int(r["N"]), float(r["cpu_s_per_step"])) for r in rows if r["kernel"] == k]
    ax.loglog([p[0] for p in pts], [p[1] for p in pts], "o-", label=k)
n0 = min(int(r["N"]) for r in rows); n1 = max(int(r["N"]) for r in rows)
c0 = min(float(r["cpu_s_per_step"]) for r in rows if int(r["N"]) == n0)
ax.loglog([n0, n1], [c0, c0 * n1 / n0], "k--", lw=0.8, label="slope 1 (O(N))")
ax.set_xlabel("N (discs)"); ax.set_ylabel("processor s per step (50 sweeps)")
ax.set_title("quicksand, time per step against N"); ax.legend(); ax.grid(True, which="both", lw=0.3)
fig.tight_layout(); fig.savefig(out + "/scaling.png", dpi=120)
PY
echo "run_scaling: wrote $out/scaling.{csv,md,png}" >&2
