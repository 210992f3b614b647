#!/usr/bin/env bash
# Installs the Debian 12 packages that quicksand's build, tests and tools need. Idempotent: it asks
# apt only for what is missing, so a second run costs a dpkg query and nothing else.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config git
  libgtest-dev libgmock-dev libbenchmark-dev
  clang libclang-rt-14-dev clang-format
  libtomlplusplus-dev libcairo2-dev
  nlohmann-json3-dev                # the one JSON writer, header-only (decision 0009)
  python3-matplotlib python3-numpy  # the study's figures, run by /usr/bin/python3 (decision 0007)
  libopenmpi-dev openmpi-bin        # the optional MPI study runner (-DQS_MPI=ON), tested in CI
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi

echo "install-deps: installing ${missing[*]}" >&2
sudo_cmd=()
if [ "$(id -u)" -ne 0 ]; then sudo_cmd=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo_cmd[@]}" apt-get update -qq
"${sudo_cmd[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}" >/dev/null
