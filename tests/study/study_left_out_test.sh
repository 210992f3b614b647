#!/usr/bin/env bash
# A density that a seed's sample cannot reach (a target below its minimal fraction) gets no runs of
# that seed, and the study and its report say so (docs/study.md, "Densities a seed cannot reach");
# a density it reaches keeps its runs.
# usage: study_left_out_test.sh QUICKSAND STUDY.toml
set -euo pipefail
qs=$1
study=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

# No loose-end removal brings a settled deposit to nu = 0.05; "max" needs none.
"$qs" study "$study" --out "$work/s" --jobs 2 --set 'study.densities=["max", 0.05]' \
  --set 'study.forces=[3.0]' 2>"$work/log"
line="study: density 0.050: seed 5 left out, its sample stops at ν = "
grep -q "$line" "$work/log" || { echo "FAIL: no left-out line"; cat "$work/log"; exit 1; }
rows=$(($(wc -l <"$work/s/runs.csv") - 1))
if [ "$rows" -ne 1 ]; then echo "FAIL: expected the 1 run at max, got $rows"; exit 1; fi
if ! cut -d, -f1 "$work/s/runs.csv" | tail -n +2 | grep -qx max; then
  echo "FAIL: the run left is not the max density's"; cat "$work/s/runs.csv"; exit 1
fi
test ! -e "$work/s/runs/0.050"
/usr/bin/python3 - "$work/s/report/summary.json" <<'PY'
import json, sys
notes = json.load(open(sys.argv[1]))["notes"]
assert any(n.startswith("density 0.050: seed 5 left out") for n in notes), notes
PY
grep -q "density 0.050: seed 5 left out" "$work/s/report/index.html" ||
  { echo "FAIL: index.html does not say it"; exit 1; }
grep -q "^- density 0.050: seed 5 left out" "$work/s/report/comparison.md" ||
  { echo "FAIL: comparison.md does not say it"; exit 1; }
echo "ok: density 0.050 left out for seed 5, max kept"
