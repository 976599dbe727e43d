#!/usr/bin/env bash
# Particle merging on the seed's 2-D dry-bed dam break at 0.005 m: runs cases/dbdb/case_dx0.005.toml and
# case_dx0.005_merging.toml (identical but for [merging]) one after the other with the same threads, then
# prints tools/compare_runs.py's table (wall time, particle counts, gauge and centre-line differences) and
# draws the particle count over time.
#   scripts/compare_merging.sh [OUT_DIR] [THREADS]     (default out/merging, 2 threads)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/apps/swsph
out=${1:-out/merging}
threads=${2:-2}
[ -x "$exe" ] || bash scripts/setup.sh
mkdir -p "$out"
"$exe" run cases/dbdb/case_dx0.005.toml --threads "$threads" --quiet --out "$out/without" > "$out/without.log" 2>&1
"$exe" run cases/dbdb/case_dx0.005_merging.toml --threads "$threads" --quiet --out "$out/with" > "$out/with.log" 2>&1
/usr/bin/python3 tools/compare_runs.py "$out/without" "$out/with" --png "$out/particle_count.png" | tee "$out/comparison.md"
