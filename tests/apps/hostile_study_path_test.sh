#!/usr/bin/env bash
# `quicksand study` starts its plotting child without a shell: an output folder whose name holds
# quotes, `$(...)`, spaces and a newline gets its report, and no part of the name runs.
# usage: hostile_study_path_test.sh QUICKSAND STUDY.toml
set -euo pipefail
qs=$1
study=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cd "$work"
name="st'; touch PWNED1; echo '\"\$(touch PWNED2)\" \`touch PWNED3\`
x"
"$qs" study "$study" --out "$work/$name" --jobs 2 -q
if find "$work" / -maxdepth 1 -name 'PWNED*' 2>/dev/null | grep -q .; then
  echo "FAIL: a part of the folder name ran as a command"; exit 1
fi
test -s "$work/$name/report/index.html" || { echo "FAIL: no report in the hostile folder"; exit 1; }
echo "hostile output folder: report written, nothing ran"
