#!/usr/bin/env bash
# Reproduces the seed's Table 1 (three stabilisers), the seven-kernel comparison of its Figure 1 and its
# Table 2 (wet dam break) with the bundled 1-D cases, and prints them as markdown tables.
#   scripts/validation_1d.sh [OUT_DIR]    (default out/validation_1d; needs a built build/apps/swsph)
set -euo pipefail
cd "$(dirname "$0")/.."
exe=build/apps/swsph
out=${1:-out/validation_1d}
[ -x "$exe" ] || bash scripts/setup.sh
mkdir -p "$out"
dry=cases/dam_break_1d_dry/case.toml
wet=cases/dam_break_1d_wet/case.toml
run() { local dir=$1; shift; "$exe" run "$@" --out "$out/$dir" --quiet > "$out/$dir.log" 2>&1 || true; }

for s in artificial_viscosity lax_friedrichs riemann; do
  run "dry_$s" "$dry" --set numerics.stabiliser=$s
done
# Kernels at the same support radius as the cubic spline with h = 1.2 dx (2.4 dx): h/dx = 2.4/kappa.
declare -A kappa=([cubic_spline]=2 [quadratic]=2 [quartic_spline]=2.5 [quintic_spline]=3 [gaussian]=3
                  [super_gaussian]=3 [bell]=1)
for k in cubic_spline super_gaussian quadratic gaussian quartic_spline quintic_spline bell; do
  hk=$(/usr/bin/python3 -c "print(2.4/${kappa[$k]})")
  run "kernel_$k" "$dry" --set numerics.kernel=$k --set numerics.h_over_dx=$hk
done
run wet "$wet"

cols=speed_mean_absolute_error,speed_mean_relative_error,speed_error_std_dev,depth_mean_absolute_error,depth_mean_relative_error,depth_error_std_dev
echo "### Dry dam break at 50 s vs Ritter (seed Table 1), cubic B-spline"
tools/metrics_table.py "artificial viscosity=$out/dry_artificial_viscosity" "Lax-Friedrichs=$out/dry_lax_friedrichs" \
  "two-shocks Riemann=$out/dry_riemann" --metrics "$cols"
echo
echo "### Seven kernels, two-shocks Riemann, same support radius 2.4 dx (seed Figure 1)"
args=()
for k in cubic_spline super_gaussian quadratic gaussian quartic_spline quintic_spline bell; do args+=("$k=$out/kernel_$k"); done
tools/metrics_table.py "${args[@]}" --metrics "$cols"
echo
echo "### Wet dam break vs Stoker (seed Table 2), Riemann + cubic B-spline, at 30 s and 50 s"
tools/metrics_table.py "wet=$out/wet" --metrics speed_mean_absolute_error_t30,speed_mean_absolute_error,depth_mean_absolute_error_t30,depth_mean_absolute_error,speed_mean_relative_error_t30,speed_mean_relative_error,depth_mean_relative_error_t30,depth_mean_relative_error,speed_error_std_dev_t30,speed_error_std_dev,depth_error_std_dev_t30,depth_error_std_dev,shock_position_error_dx_t30,shock_position_error_dx
