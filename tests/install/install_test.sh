#!/usr/bin/env bash
# `cmake --install` into a temporary prefix, then use it as a user would: a consumer project finds
# the engine with find_package(quicksand) and runs; the same program builds with pkg-config; the
# installed binary runs and finds its plotting script relative to itself, also after the prefix has
# moved; the installed Python module imports from there (docs/install.md).
# usage: install_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build=$1
source=$2
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

cmake --install "$build" --prefix "$work/prefix" >/dev/null
echo "installed: $(cd "$work/prefix" && find . -type f | sort | grep -v /examples/ | tr '\n' ' ')"

cmake -S "$source/tests/install/consumer" -B "$work/consumer" -G Ninja \
  -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$work/prefix" >/dev/null
cmake --build "$work/consumer" >/dev/null
"$work/consumer/consumer"

pc=$(dirname "$(find "$work/prefix" -name quicksand.pc)")
# shellcheck disable=SC2046
c++ -std=c++20 -O2 "$source/tests/install/consumer/main.cpp" \
  $(PKG_CONFIG_PATH=$pc pkg-config --cflags --libs quicksand) -o "$work/consumer_pc"
"$work/consumer_pc" | tail -n 1 | sed 's/^consumer/consumer (pkg-config)/'

mv "$work/prefix" "$work/moved"
version=$("$work/moved/bin/quicksand" --version)
echo "$version" | grep -qx "data: $work/moved/share/quicksand" || {
  echo "FAIL: the moved binary does not find share/quicksand beside itself:"; echo "$version"
  exit 1; }
test -f "$work/moved/share/quicksand/plot_study.py"
echo "binary: $(echo "$version" | head -n 1), data found beside it after the move"

module=$(find "$work/moved" -name 'quicksand*.so' | head -n 1)
if [ -n "$module" ]; then
  PYTHONPATH=$(dirname "$module") /usr/bin/python3 -c "
import quicksand, sys
assert quicksand.__file__.startswith('$work/moved'), quicksand.__file__
print('python: quicksand', quicksand.__version__, 'from the prefix')"
else
  echo "python: no module installed (a build with QS_PYTHON=OFF)"
fi
echo "install test: OK"
