#!/usr/bin/env bash
# Builds if needed and runs the default test suite (the long validations are behind `ctest -L validation`).
# Extra arguments go to ctest, e.g. scripts/test.sh -L validation.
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
