#!/usr/bin/env bash
# Installs the Debian 12 packages quicksand needs. Idempotent: it asks apt only for what is
# missing, so a second run costs a dpkg query and nothing else.
#   scripts/install-deps.sh         what a user's build and run need (run.sh)
#   scripts/install-deps.sh --dev   that, and what the tests, formatting, sanitizers, fuzzing and
#                                   the MPI check of CI need (test.sh, .ci/run)
set -euo pipefail

user_packages=(
  build-essential cmake ninja-build pkg-config git
  libtomlplusplus-dev libcairo2-dev
  nlohmann-json3-dev                # the one JSON writer, header-only (decision 0009)
  python3-matplotlib python3-numpy  # the study's figures, run by /usr/bin/python3 (decision 0007)
  pybind11-dev python3-pybind11 python3-dev  # the Python module (docs/python.md)
)
dev_packages=(
  libgtest-dev                      # the C++ tests
  python3-pytest                    # the Python module's tests
  chromium                          # the viewer's test in a real browser (docs/viewer.md)
  clang-format                      # the formatting check
  clang libclang-rt-14-dev          # libFuzzer and the sanitizers' runtime
  libopenmpi-dev openmpi-bin        # the optional MPI study runner (-DQS_MPI=ON), tested in CI
)

packages=("${user_packages[@]}")
case "${1:-}" in
  --dev) packages+=("${dev_packages[@]}") ;;
  "") ;;
  *) echo "usage: scripts/install-deps.sh [--dev]" >&2; exit 2 ;;
esac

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
