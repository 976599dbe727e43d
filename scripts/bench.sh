#!/usr/bin/env bash
# The seed's timing study on the configurations that fit this machine (its Tables 4, 5 and 7): DBDB at
# 0.015 / 0.010 / 0.005 m and the box obstacle at 0.01 / 0.005 m, each for N steps after a warm-up, at 1 and
# 2 threads under OpenMP and TBB. Writes OUT/<case>/bench.json and prints one markdown table.
#   scripts/bench.sh [OUT_DIR] [STEPS]     (default out/bench, 50 steps)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/apps/swsph
out=${1:-out/bench}
steps=${2:-50}
[ -x "$exe" ] || bash scripts/setup.sh
mkdir -p "$out"
for c in dbdb/case.toml dbdb/case_dx0.010.toml dbdb/case_dx0.005.toml box_obstacle/case.toml \
         box_obstacle/case_dx0.005.toml; do
  name=$(echo "$c" | tr '/' '_' | sed 's/\.toml$//')
  "$exe" bench "cases/$c" --steps "$steps" --warmup 10 --threads 1,2 --backend openmp,tbb \
    --set output.vtu=false --out "$out/$name" > "$out/$name.log" 2>&1
done
/usr/bin/python3 - "$out" <<'PY'
import glob, json, os, sys
out = sys.argv[1]
print("| case | particles | backend | threads | particle-steps/s | R(t) s | C(t) s | A(t) s | speed-up | efficiency |")
print("|---|---|---|---|---|---|---|---|---|---|")
for f in sorted(glob.glob(os.path.join(out, "*", "bench.json"))):
    b = json.load(open(f))
    name = os.path.basename(os.path.dirname(f))
    for r in b["runs"]:
        print(f"| {name} | {r['particles']} | {r['backend']} | {r['threads']} | {r['particle_steps_per_second']:.4g} | "
              f"{r['R_seconds']:.3f} | {r['C_seconds']:.3f} | {r['A_seconds']:.3f} | {r['speed_up']:.2f} | "
              f"{100*r['parallel_efficiency']:.0f} % |")
PY
