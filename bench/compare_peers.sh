#!/usr/bin/env bash
# Runs quicksand's settle2d and the peer codes of ../shared/bench (Box2D, LAMMPS) on the same scene
# (settle2d_jitter_N, T = 30), one after the other, several repetitions, and writes
#   bench/results/<machine>/compare_peers.csv  (one row per run, appended)
#   bench/results/<machine>/compare_peers.md   (medians, min-max spread, ratios; rewritten)
# Every code is timed as a whole process with /usr/bin/time -v; the peers' own analyze.py computes
# the same metrics (max overlap, settled or not) for every code from its final state.
#
# usage: bench/compare_peers.sh [SIZES="4000 16000"] [REPS=3] [CODES="qs qs2 box2d lammps"]
#   qs     quicksand, coloured NSGS, 1 thread, eps = QS_TOL (default 1e-4), dt 0.01
#   qs2    the same with 2 threads
#   qsaa   coloured NSGS with Anderson mixing of depth 3 (docs/theory.md section 4.1), 1 thread
#   qsd    domain-wise NSGS (2 domains, coloured within each), 1 thread; qsd2: 2 threads
#   qsref  quicksand's scalar reference kernel (slow; for the record)
#   qsdef  quicksand with the default solver kernel (`auto`: `colored` on this frictional scene)
#   qsfast quicksand's `fast` kernel (the default before `auto`), 1 thread
#   box2d  Box2D 2.4.1, the best settled run of ../shared/bench/RESULTS.md: dt 1/120, 8/3
#          iterations, sleeping on, lengths x2
#   lammps LAMMPS pair granular, kn scaled with N, dt = t_c/20 (run_lammps.sh defaults)
# Env: QS_MACHINE (default hostname -s), QS_SHARED (default ../shared), QS_TOL, QS_DT.
# Bench-only Debian packages (lammps, libbox2d-dev, python3-numpy, python3-scipy, time) are
# installed here when missing; the project itself does not need them.
set -euo pipefail
source "$(dirname "$0")/results_dir.sh"
sizes=${1:-"4000 16000"}
reps=${2:-3}
codes=${3:-"qs qs2 box2d lammps"}
shared=${QS_SHARED:-$root/../shared}
tol=${QS_TOL:-1e-4}
dt=${QS_DT:-0.01}
csv=$out/compare_peers.csv
md=$out/compare_peers.md

need=()
for p in lammps libbox2d-dev python3-numpy python3-scipy time; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || need+=("$p")
done
if [ ${#need[@]} -gt 0 ]; then
  sudo_cmd=()
  [ "$(id -u)" -ne 0 ] && sudo_cmd=(sudo)
  DEBIAN_FRONTEND=noninteractive "${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends \
    "${need[@]}" >/dev/null
fi

# Its own Release build of the benchmark alone (the project's build/ may hold other work).
"$root/scripts/install-deps.sh"
cmake -S "$root" -B "$root/build-bench" -G Ninja -DCMAKE_BUILD_TYPE=Release -DQS_BUILD_TESTS=OFF \
  >/dev/null
cmake --build "$root/build-bench" -j 2 --target qs_settle2d >/dev/null
qs_bin=$root/build-bench/bench/qs_settle2d
# ../shared is read-only and the peer scripts write next to themselves: work on a copy.
peers=$(mktemp -d /tmp/qs_peers.XXXXXX)
cp -r "$shared/bench/." "$peers/"
export CASE=settle2d_jitter T=30
commit=$(git -C "$root" rev-parse --short HEAD)
[ -f "$csv" ] || echo "date,commit,machine,N,code,rep,wall_s,user_s,overlap_max_rel,settled,KE,vmax,floor_over_weight,sweeps_per_step,load1" >"$csv"

py=python3
for p in $(type -ap python3); do if $p -c 'import numpy' 2>/dev/null; then py=$p; break; fi; done

# Reads metrics.json: wall_s user_s overlap_max_rel settled KE vmax.
summarise() {
  "$py" - "$1" <<'EOF'
import json, sys
d = json.load(open(sys.argv[1]))
pk = d.get("KE_peak", float("nan"))
settled = int(d["KE"] <= 1e-6 * pk and d["vmax"] < 0.02)
print(d.get("wall_s", float("nan")), d.get("user_s", float("nan")), d["overlap_max_rel"], settled,
      d["KE"], d["vmax"])
EOF
}

run_qs() {  # N rep code kernel threads anderson
  local n=$1 rep=$2 code=$3 kernel=$4 threads=$5 anderson=${6:-0}
  local o=$peers/out/$CASE/${code}_${n}_r$rep
  mkdir -p "$o"
  env time -v -o "$o/time.txt" "$qs_bin" "$peers/${CASE}_$n.txt" --T "$T" --dt "$dt" --tol "$tol" \
    --kernel "$kernel" --threads "$threads" --anderson "$anderson" --out "$o" >"$o/log.txt"
  "$py" "$peers/analyze.py" --peer "$code" --N "$n" --state "$o/final.txt" --time "$o/time.txt" \
    --ke "$o/ke.txt" --out "$o/metrics.json" >/dev/null
  read -r wall user ov settled ke vmax < <(summarise "$o/metrics.json")
  local floor sweeps
  floor=$(awk '$1 == "floor_force_over_weight" {print $2}' "$o/log.txt")
  sweeps=$(awk '$1 == "sweeps_per_step" {print $2}' "$o/log.txt")
  echo "$(date -u +%FT%TZ),$commit,$machine,$n,$code,$rep,$wall,$user,$ov,$settled,$ke,$vmax,$floor,$sweeps,$(cut -d' ' -f1 /proc/loadavg)" >>"$csv"
}

run_peer() {  # N rep code
  local n=$1 rep=$2 code=$3 dir
  case $code in
    box2d)
      "$peers/run_box2d.sh" "$n" 0.00833333333333333 8 3 1 2 >/dev/null
      dir=$peers/out/$CASE/box2d_${n}_0.00833333333333333_8_3_s1_x2
      ;;
    lammps)
      "$peers/run_lammps.sh" "$n" >/dev/null
      dir=$(ls -d "$peers"/out/$CASE/lammps_"${n}"_k* | head -1)
      ;;
  esac
  read -r wall user ov settled ke vmax < <(summarise "$dir/metrics.json")
  echo "$(date -u +%FT%TZ),$commit,$machine,$n,$code,$rep,$wall,$user,$ov,$settled,$ke,$vmax,,,$(cut -d' ' -f1 /proc/loadavg)" >>"$csv"
  rm -rf "$dir"
}

started=$(date -u +%FT%TZ)
for n in $sizes; do
  [ -f "$peers/${CASE}_$n.txt" ] || (cd "$peers" && python3 gen_settle2d.py --jitter "$n" >/dev/null)
  for rep in $(seq 1 "$reps"); do
    for code in $codes; do
      echo "compare_peers: N=$n rep=$rep $code" >&2
      case $code in
        qs) run_qs "$n" "$rep" qs colored 1 ;;
        qs2) run_qs "$n" "$rep" qs2 colored 2 ;;
        qsaa) run_qs "$n" "$rep" qsaa colored 1 3 ;;
        qsd) run_qs "$n" "$rep" qsd domains 1 ;;
        qsd2) run_qs "$n" "$rep" qsd2 domains 2 ;;
        qsref) run_qs "$n" "$rep" qsref reference 1 ;;
        qsdef) run_qs "$n" "$rep" qsdef auto 1 ;;
        qsfast) run_qs "$n" "$rep" qsfast fast 1 ;;
        box2d | lammps) run_peer "$n" "$rep" "$code" ;;
        *) echo "compare_peers: unknown code $code" >&2; exit 2 ;;
      esac
    done
  done
done
rm -rf "$peers"

"$py" - "$csv" "$md" "bench/compare_peers.sh \"$sizes\" $reps \"$codes\"" "$tol" "$dt" "$started" <<'EOF'
import csv, statistics, sys
rows = list(csv.DictReader(open(sys.argv[1])))
cmd, tol, dt, started = sys.argv[3], sys.argv[4], sys.argv[5], sys.argv[6]
names = {"qs": "quicksand, coloured NSGS, 1 thread (eps %s, dt %s)" % (tol, dt),
         "qs2": "quicksand, coloured NSGS, 2 threads (eps %s, dt %s)" % (tol, dt),
         "qsaa": "quicksand, coloured NSGS + Anderson(3), 1 thread (eps %s, dt %s)" % (tol, dt),
         "qsd": "quicksand, domain-wise NSGS (2 domains), 1 thread (eps %s, dt %s)" % (tol, dt),
         "qsd2": "quicksand, domain-wise NSGS (2 domains), 2 threads (eps %s, dt %s)" % (tol, dt),
         "qsref": "quicksand, scalar reference kernel (eps %s, dt %s)" % (tol, dt),
         "qsdef": "quicksand, default kernel (auto: coloured here), 1 thread (eps %s, dt %s)" % (tol, dt),
         "qsfast": "quicksand, fast kernel, 1 thread (eps %s, dt %s)" % (tol, dt),
         "box2d": "Box2D 2.4.1 (dt 1/120, 8/3 it, sleep on, x2)",
         "lammps": "LAMMPS 2022 granular (dt t_c/20)"}


def table(f, rows):
    groups = {}
    for r in rows:
        groups.setdefault((int(r["N"]), r["code"]), []).append(r)
    med = {k: statistics.median(float(r["wall_s"]) for r in v) for k, v in groups.items()}
    cpu = {k: statistics.median(float(r["user_s"]) for r in v) for k, v in groups.items()}
    f.write("| N | code | runs | median wall s | min-max s | max overlap / r_mean | settled | "
            "floor / weight | sweeps/step | wall / Box2D | wall / LAMMPS | median user s | user / Box2D | "
            "user / LAMMPS | load (1 min) |\n")
    f.write("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n")
    for (n, code) in sorted(groups, key=lambda k: (k[0], list(names).index(k[1]) if k[1] in names else 99)):
        v = groups[(n, code)]
        w = [float(r["wall_s"]) for r in v]
        ov = statistics.median(float(r["overlap_max_rel"]) for r in v)
        st = sum(int(r["settled"]) for r in v)
        fl = [r["floor_over_weight"] for r in v if r["floor_over_weight"]]
        sw = [r["sweeps_per_step"] for r in v if r["sweeps_per_step"]]
        ld = statistics.median(float(r["load1"]) for r in v)
        rb = med[(n, code)] / med[(n, "box2d")] if (n, "box2d") in med else float("nan")
        rl = med[(n, code)] / med[(n, "lammps")] if (n, "lammps") in med else float("nan")
        ub = cpu[(n, code)] / cpu[(n, "box2d")] if (n, "box2d") in cpu else float("nan")
        ul = cpu[(n, code)] / cpu[(n, "lammps")] if (n, "lammps") in cpu else float("nan")
        f.write("| %d | %s | %d | %.2f | %.2f-%.2f | %.2f %% | %d/%d | %s | %s | %.2f | %.2f | %.2f "
                "| %.2f | %.2f | %.1f |\n"
                % (n, names.get(code, code), len(v), med[(n, code)], min(w), max(w), 100 * ov, st,
                   len(v), fl[-1] if fl else "-", sw[-1] if sw else "-", rb, rl, cpu[(n, code)], ub,
                   ul, ld))


this = [r for r in rows if r["date"] >= started]
with open(sys.argv[2], "w") as f:
    f.write("# settle2d_jitter, T = 30: quicksand against the peers, whole-process wall time\n\n")
    f.write("## The last command's runs\n\nCommand: `%s` (commit %s, started %s); its ratios "
            "compare runs made one after the other in that command.\n\n"
            % (cmd, ", ".join(sorted({r["commit"] for r in this})) or "-", started))
    table(f, this)
    f.write("\n## Every run so far\n\nThe rows of compare_peers.csv, commits %s; medians over runs "
            "of different commands and loads.\n\n" % ", ".join(sorted({r["commit"] for r in rows})))
    table(f, rows)
    f.write("\nRatios are of medians. Wall time is what the targets name; user CPU time "
            "(all threads) is shown beside it because the cores may have been shared with other "
            "jobs (load average in the last column and per run in the CSV): with a load above the "
            "core count, wall time includes time the process waited for a core.\n")
EOF
echo "compare_peers: wrote $md" >&2
