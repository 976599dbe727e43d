#!/usr/bin/env bash
# Builds if needed and runs the default test suite (validations are behind `ctest -L validation`, the finest
# spacings, minutes to hours each, also behind `ctest -L long`; `-L validation -LE long` runs the 5-minute set).
# Extra arguments go to ctest, e.g. scripts/test.sh -L validation -LE long.
set -euo pipefail
cd "$(dirname "$0")/.."
if [ ! -f build/CMakeCache.txt ]; then
  bash scripts/setup.sh
fi
cmake --build build -j "$(nproc 2>/dev/null || echo 2)"
if [ $# -eq 0 ]; then
  set -- -LE validation
fi
cd build && ctest --output-on-failure -j "$(nproc 2>/dev/null || echo 2)" "$@"
