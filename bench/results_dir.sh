# Sourced by the bench scripts: root (the checkout), machine (QS_MACHINE, default the host's short
# name: the figures in results/vm were made on the host "vm") and out, the folder
# bench/results/<machine>, made if missing.
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
machine=${QS_MACHINE:-$(hostname -s)}
out=$root/bench/results/$machine
mkdir -p "$out"
