#!/usr/bin/env bash
# The quicksand workload, baseline against candidate, in one command (bench/README.md):
#   - `quicksand study bench/workload/workload.toml --jobs 1`: prepares the default sample (600
#     grains, width 24, seed 1: settling, the barely-stable F_c search, the 25-unit check at F_c)
#     and runs the penetrations at F_d/F_c = 0.3, 1 and 3;
#   - `qs_hold` (bench/hold.cpp) holds that sample at 1.0 and 0.9 of its F_c for 25 time units:
#     it must stand at F_c and collapse at 0.9 F_c; the candidate also holds the baseline's sample;
#   - with --quick, the quick preset (bench/workload/quick.toml, examples/study_quick.toml with
#     every parameter written out) on all cores, back to back.
# Both sides read the same spec files, with every model parameter written out, so that a change of
# a default between the commits does not enter the ratios; both run the solver defaults of their
# own commit (the solver a user gets). Each side is checked out with `git worktree` into a
# temporary folder and built there (Release, no tests); bench/hold.cpp is added to a side that
# lacks it. The sides run in turn, baseline first, REPS times.
#
# usage: bench/workload.sh [--base COMMIT] [--cand COMMIT] [--reps N] [--quick] [--keep]
#   --base  baseline commit (default 9a82866); --cand  commit under test (default HEAD)
#   --keep  keep the temporary folder (its path is printed)
# Env: QS_MACHINE (default hostname -s). Writes bench/results/<machine>/workload.md and
# workload.csv (one row per run and side; rewritten).
set -euo pipefail
source "$(dirname "$0")/results_dir.sh"
base=9a82866
cand=HEAD
reps=1
quick=0
keep=0
while [ $# -gt 0 ]; do
  case $1 in
    --base) base=$2; shift 2 ;;
    --cand) cand=$2; shift 2 ;;
    --reps) reps=$2; shift 2 ;;
    --quick) quick=1; shift ;;
    --keep) keep=1; shift ;;
    *) echo "workload.sh: unknown argument '$1' (see the usage at the top of the script)" >&2; exit 2 ;;
  esac
done
results=$out
command -v /usr/bin/time >/dev/null || { echo "workload.sh: /usr/bin/time is missing (Debian package time)" >&2; exit 2; }

work=$(mktemp -d /tmp/qs_workload.XXXXXX)
cleanup() {
  for side in base cand; do
    [ -d "$work/$side/src" ] && git -C "$root" worktree remove --force "$work/$side/src" >/dev/null 2>&1 || true
  done
  if [ "$keep" = 1 ]; then echo "workload.sh: kept $work"; else rm -rf "$work"; fi
}
trap cleanup EXIT

build_side() {  # side commit
  local side=$1 commit=$2 src=$work/$1/src
  mkdir -p "$work/$side"
  git -C "$root" worktree add --detach "$src" "$commit" >/dev/null 2>&1
  if [ ! -f "$src/bench/hold.cpp" ]; then
    cp "$root/bench/hold.cpp" "$src/bench/hold.cpp"
    printf 'add_executable(qs_hold hold.cpp)\ntarget_link_libraries(qs_hold PRIVATE qs_experiments qs_io)\n' \
      >>"$src/bench/CMakeLists.txt"
  fi
  cmake -S "$src" -B "$src/build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DQS_BUILD_TESTS=OFF >/dev/null
  cmake --build "$src/build" -j "$(nproc)" --target quicksand qs_hold >/dev/null
  git -C "$src" rev-parse --short HEAD >"$work/$side/commit"
}

echo "workload.sh: building $base (baseline) and $cand (candidate) in $work"
build_side base "$base"
build_side cand "$cand"

timed() {  # file command...: wall, user, system seconds and peak RSS (KiB) into file
  local file=$1; shift
  /usr/bin/time -f '%e %U %S %M' -o "$file" "$@"
}

for rep in $(seq 1 "$reps"); do
  for side in base cand; do
    bin=$work/$side/src/build
    out=$work/$side/r$rep
    mkdir -p "$out"
    echo "workload.sh: rep $rep, $side: study"
    uptime >"$out/load_before"
    timed "$out/study.time" "$bin/quicksand" study "$root/bench/workload/workload.toml" \
      --jobs 1 --quiet --out "$out/study" >"$out/study.log" 2>&1
    echo "workload.sh: rep $rep, $side: hold"
    timed "$out/hold.time" "$bin/bench/qs_hold" "$out/study/samples/seed_1_max/sample.qsc" \
      --time 25 1 0.9 >"$out/hold.txt"
    if [ "$side" = cand ]; then
      "$bin/bench/qs_hold" "$work/base/r$rep/study/samples/seed_1_max/sample.qsc" --time 25 1 0.9 \
        >"$out/hold_cross.txt"
    fi
    uptime >"$out/load_after"
  done
  if [ "$quick" = 1 ]; then
    for side in base cand; do
      out=$work/$side/r$rep
      echo "workload.sh: rep $rep, $side: quick preset"
      timed "$out/quick.time" "$work/$side/src/build/quicksand" study \
        "$root/bench/workload/quick.toml" --quiet --out "$out/quick" >"$out/quick.log" 2>&1
    done
  fi
done

python3 "$root/bench/workload/report.py" "$work" "$reps" "$results" \
  "bench/workload.sh --base $base --cand $cand --reps $reps$([ "$quick" = 1 ] && echo ' --quick')"
echo "workload.sh: wrote $results/workload.md"
