#!/usr/bin/env bash
# Peak resident memory of `quicksand run` on N discs (docs/reliability.md, "Limits up front"): a
# square lattice of touching discs of radius 0.5 on a floor, 3 steps, a series row each step, no
# frames or images, and the final checkpoint. The peak is the kernel's (getrusage of the finished
# child, ru_maxrss). One Markdown row per N is appended to bench/results/$QS_MACHINE/memory.md
# (QS_MACHINE: bench/results_dir.sh). Target: at most 1 KiB a disc at N = 10^6.
# usage: bench/memory.sh [N ...]   (default: 100000 1000000)
set -euo pipefail
source "$(dirname "$0")/results_dir.sh"
sizes=("$@")
[ ${#sizes[@]} -gt 0 ] || sizes=(100000 1000000)
"$root/scripts/build.sh" >/dev/null
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
table=$out/memory.md
if [ ! -f "$table" ]; then
  {
    echo "# Peak resident memory of quicksand run"
    echo
    echo "Command: \`bench/memory.sh N...\`: a square lattice of N touching discs (r = 0.5) on a floor,"
    echo "3 steps, a series row a step, no frames or images, the final checkpoint written; the peak is"
    echo "the kernel's ru_maxrss of the finished process. $(nproc) cores, $(free -g | awk '/Mem:/ {print $2}') GiB."
    echo
    echo "| commit | N | contacts | peak RSS (MiB) | bytes a disc | wall s |"
    echo "|---|---|---|---|---|---|"
  } >"$table"
fi
for n in "${sizes[@]}"; do
  columns=$(/usr/bin/python3 -c "import math; print(int(math.sqrt($n)))")
  cat >"$work/scene.toml" <<SCENE
[solver]
dt = 0.01
max_sweeps = 50
[[particles]]
kind = "lattice"
count = $n
columns = $columns
origin = [0.5, 0.5]
spacing = 1.0
radius = 0.5
[[walls]]
kind = "half_plane"
point = [0, 0]
normal = [0, 1]
[stop]
steps = 3
[output]
series_interval = 0.01
frame_interval = 0
image_interval = 0
checkpoint_interval = 0
SCENE
  row=$(/usr/bin/python3 - "$root/build/quicksand" "$work/scene.toml" "$work/run_$n" "$n" <<'PY'
import json, resource, subprocess, sys, time
qs, scene, out, n = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
start = time.monotonic()
subprocess.run([qs, "run", scene, "--out", out, "-q"], check=True)
wall = time.monotonic() - start
peak_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
contacts = json.load(open(out + "/manifest.json"))["final"]["contacts"]
print("%d | %d | %.0f | %.0f | %.1f" % (n, contacts, peak_kib / 1024, peak_kib * 1024 / n, wall))
PY
)
  rm -rf "$work/run_$n"
  echo "| $(git -C "$root" rev-parse --short HEAD) | $row |" | tee -a "$table"
done
