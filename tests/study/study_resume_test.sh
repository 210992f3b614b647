#!/usr/bin/env bash
# A study killed mid-way and resumed ends exactly as an uninterrupted one: same runs.csv, same
# time series, no run lost or counted twice; and so does one grown by a density or a force. With a third argument (an MPI build of quicksand),
# the same study under `mpirun -np 2` gives the same results too, and so does one whose rank 1 is
# killed (SIGKILL) after its first run and which is then resumed under mpirun.
# usage: study_resume_test.sh QUICKSAND STUDY.toml [MPI_QUICKSAND]
set -euo pipefail
qs=$1
study=$2
mpi_qs=${3:-}
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

"$qs" study "$study" --out "$work/whole" --jobs 2 -q

# Killed (SIGKILL) after two tasks: the sample and one run.
set +e
"$qs" study "$study" --out "$work/killed" --jobs 1 -q --kill-after-tasks 2
status=$?
set -e
if [ "$status" -ne 137 ]; then echo "FAIL: expected the kill (exit 137), got $status"; exit 1; fi
if [ -e "$work/killed/runs.csv" ]; then echo "FAIL: a killed study wrote runs.csv"; exit 1; fi
done_before=$(find "$work/killed/runs" -name COMPLETE | wc -l)
if [ "$done_before" -ne 1 ]; then echo "FAIL: expected 1 complete run, found $done_before"; exit 1; fi

"$qs" study "$study" --out "$work/killed" --jobs 2 2>"$work/resume.log"
grep -q "resumed: 1 of 4 runs were already complete" "$work/resume.log" || {
  echo "FAIL: resume did not report the finished run"; cat "$work/resume.log"; exit 1; }

cmp "$work/whole/runs.csv" "$work/killed/runs.csv"
rows=$(($(wc -l <"$work/whole/runs.csv") - 1))
if [ "$rows" -ne 4 ]; then echo "FAIL: expected 4 runs, got $rows"; exit 1; fi
for f in $(cd "$work/whole" && find runs -name series.csv | sort); do
  cmp "$work/whole/$f" "$work/killed/$f"
done
test -s "$work/killed/report/summary.json"
test -s "$work/killed/report/index.html"

# The folder's tasks were made from other inputs: refused (exit 2), naming the key, nothing touched.
set +e
"$qs" study "$study" --out "$work/killed" --jobs 2 -q --set penetration.max_time=20 \
  2>"$work/changed.log"
status=$?
set -e
if [ "$status" -ne 2 ]; then echo "FAIL: changed inputs: expected exit 2, got $status"; exit 1; fi
grep -q "penetration.max_time = 40.0 (inputs.json), this study has 20.0" "$work/changed.log" || {
  echo "FAIL: the refusal did not name the key"; cat "$work/changed.log"; exit 1; }
cmp "$work/whole/runs.csv" "$work/killed/runs.csv"

# A study grown by a density at the end of its list, or by a force at the end of its list, keeps
# its runs and ends as the longer study run from the start: the same runs.csv and time series.
# usage: grown_equals_whole NAME SET KEPT (SET: the shorter list, KEPT: a run it made)
grown_equals_whole() {
  local out=$work/$1
  "$qs" study "$study" --out "$out" --jobs 2 -q --set "$2"
  cp "$out/$3/series.csv" "$work/$1_kept.csv"
  "$qs" study "$study" --out "$out" --jobs 2 2>"$work/$1.log"
  grep -q "resumed: 2 of 4 runs were already complete" "$work/$1.log" || {
    echo "FAIL: the study grown from $2 did not keep its runs"; cat "$work/$1.log"; exit 1; }
  cmp "$work/$1_kept.csv" "$out/$3/series.csv"
  cmp "$work/whole/runs.csv" "$out/runs.csv"
  for f in $(cd "$work/whole" && find runs -name series.csv | sort); do
    cmp "$work/whole/$f" "$out/$f"
  done
}
grown_equals_whole grown 'study.densities=["max"]' runs/max/seed_5_x0/F3.0000
grown_equals_whole grown_f 'study.forces=[0.3]' runs/min/seed_5_x0/F0.3000

if [ -n "$mpi_qs" ]; then
  export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
  mpirun -np 2 --oversubscribe "$mpi_qs" study "$study" --out "$work/mpi" --jobs 1 \
    2>"$work/mpi.log" >/dev/null
  # Rank 0 tells each step of its samples' progress once (the rest of the list does not repeat it).
  if [ -n "$(grep '^study: samples ' "$work/mpi.log" | uniq -d)" ]; then
    echo "FAIL: the MPI study told a samples line twice"; cat "$work/mpi.log"; exit 1
  fi
  grep -q '^study: runs ' "$work/mpi.log" || { echo "FAIL: no runs progress"; cat "$work/mpi.log"; exit 1; }
  cmp "$work/whole/runs.csv" "$work/mpi/runs.csv"
  for f in $(cd "$work/whole" && find runs -name series.csv | sort); do
    cmp "$work/whole/$f" "$work/mpi/$f"
  done
  echo "MPI: 2 ranks give the same runs"

  # Rank 1 kills itself after its first run; mpirun ends the job. Resumed, the same runs.
  set +e
  timeout 600 mpirun -np 2 --oversubscribe "$mpi_qs" study "$study" --out "$work/mpi_killed" \
    --jobs 1 -q --kill-after-tasks 1 --kill-rank 1 2>"$work/mpi_killed.log"
  status=$?
  set -e
  if [ "$status" -eq 0 ] || [ "$status" -eq 124 ]; then
    echo "FAIL: a killed rank should end the MPI job (exit $status)"; cat "$work/mpi_killed.log"
    exit 1
  fi
  if [ -e "$work/mpi_killed/runs.csv" ]; then echo "FAIL: a killed MPI study wrote runs.csv"; exit 1; fi
  done_before=$(find "$work/mpi_killed/runs" -name COMPLETE | wc -l)
  if [ "$done_before" -lt 1 ] || [ "$done_before" -ge 4 ]; then
    echo "FAIL: expected some but not all runs complete after the kill, found $done_before"; exit 1
  fi
  timeout 600 mpirun -np 2 --oversubscribe "$mpi_qs" study "$study" --out "$work/mpi_killed" \
    --jobs 1 -q
  cmp "$work/whole/runs.csv" "$work/mpi_killed/runs.csv"
  for f in $(cd "$work/whole" && find runs -name series.csv | sort); do
    cmp "$work/whole/$f" "$work/mpi_killed/$f"
  done
  echo "MPI: rank 1 killed after $done_before complete runs, resumed under mpirun: the same runs"
fi
echo "study resume: killed after 2 tasks, resumed, identical to the uninterrupted study"
