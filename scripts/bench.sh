#!/usr/bin/env bash
# The seed's timing study on the configurations that fit this machine (its Tables 4, 5 and 7): DBDB at
# 0.015 / 0.010 / 0.005 m and the box obstacle at 0.01 / 0.005 m, each for N steps after a warm-up, at 1 and
# 2 threads under OpenMP and TBB. Writes OUT/<case>/bench.json and prints one markdown table, then a speed
# table against the previous benchmark output kept in docs/bench_baseline/<case>.json (where one exists).
#   scripts/bench.sh [OUT_DIR] [STEPS] [CASE...]   (default out/bench, 50 steps, the five cases above;
#                                                   a CASE is a path under cases/, e.g. dbdb/case_dx0.005.toml)
#   BASELINE=DIR scripts/bench.sh ...               compares against DIR/<case>.json instead
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/apps/swsph
out=${1:-out/bench}
steps=${2:-50}
shift $(( $# < 2 ? $# : 2 ))
cases=("$@")
[ ${#cases[@]} -gt 0 ] || cases=(dbdb/case.toml dbdb/case_dx0.010.toml dbdb/case_dx0.005.toml box_obstacle/case.toml
                                  box_obstacle/case_dx0.005.toml)
baseline=${BASELINE:-docs/bench_baseline}
[ -x "$exe" ] || bash scripts/setup.sh
mkdir -p "$out"
names=()
for c in "${cases[@]}"; do
  name=$(echo "$c" | tr '/' '_' | sed 's/\.toml$//')
  names+=("$name")
  "$exe" bench "cases/$c" --steps "$steps" --warmup 10 --threads 1,2 --backend openmp,tbb \
    --set output.vtu=false --out "$out/$name" > "$out/$name.log" 2>&1
done
echo "load at the end: $(uptime)"
/usr/bin/python3 - "$out" "$baseline" "${names[@]}" <<'PY'
import json, os, sys
out, base_dir, names = sys.argv[1], sys.argv[2], sys.argv[3:]
print("| case | particles | backend | threads | particle-steps/s | R(t) s | C(t) s | A(t) s | speed-up | efficiency "
      "| peak RSS B/particle | pairs/particle |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|")
runs = {}
for name in names:
    b = json.load(open(os.path.join(out, name, "bench.json")))
    for r in b["runs"]:
        runs[(name, r["backend"], r["threads"])] = r
        print(f"| {name} | {r['particles']} | {r['backend']} | {r['threads']} | {r['particle_steps_per_second']:.4g} | "
              f"{r['R_seconds']:.3f} | {r['C_seconds']:.3f} | {r['A_seconds']:.3f} | {r['speed_up']:.2f} | "
              f"{100*r['parallel_efficiency']:.0f} % | {r.get('peak_rss_bytes_per_particle', 0):.0f} | "
              f"{r.get('pairs_per_particle', 0):.1f} |")
rows = []
for name in names:
    f = os.path.join(base_dir, name + ".json")
    if not os.path.exists(f):
        continue
    for r in json.load(open(f))["runs"]:
        now = runs.get((name, r["backend"], r["threads"]))
        if now:
            rows.append((name, r, now))
if rows:
    print(f"\nSpeed against {base_dir} (per-step times; the baseline's steps may differ):\n")
    print("| case | backend | threads | baseline particle-steps/s | now | ratio | baseline ms/step | now ms/step |")
    print("|---|---|---|---|---|---|---|---|")
    for name, b, n in rows:
        bms = 1e3 * b["wall_seconds"] / max(b["steps"], 1)
        nms = 1e3 * n["wall_seconds"] / max(n["steps"], 1)
        print(f"| {name} | {b['backend']} | {b['threads']} | {b['particle_steps_per_second']:.4g} | "
              f"{n['particle_steps_per_second']:.4g} | {n['particle_steps_per_second'] / b['particle_steps_per_second']:.2f} | "
              f"{bms:.1f} | {nms:.1f} |")
PY
