# Case regressions and validations: each runs `swsph run` on a bundled case and checks metrics.json.
# Short ones run in the default suite; long ones carry the label `validation` (ctest -L validation), and the
# finest spacings (minutes to hours each) also the label `long` (ctest -L validation -LE long skips them,
# ctest -L long runs them).
set(CASES ${PROJECT_SOURCE_DIR}/cases)

# swsph_case_test(NAME CASE [LABEL validation [long]] [TIMEOUT s] [ARGS --set a=b ...] CHECKS "m<v" ...)
function(swsph_case_test name case)
  cmake_parse_arguments(C "" "TIMEOUT" "LABEL;ARGS;CHECKS" ${ARGN})
  add_test(NAME case_${name}
           COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:swsph> -DCASE=${CASES}/${case}
                   -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name} "-DARGS=${C_ARGS}" "-DCHECKS=${C_CHECKS}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/check_metrics.cmake)
  # A run uses every hardware thread (OpenMP): reserve two slots so `ctest -j2` never runs two at once on
  # two cores, where the oversubscribed OpenMP barriers made each run 3-4x slower.
  set_tests_properties(case_${name} PROPERTIES PROCESSORS 2)
  if(C_LABEL)
    set_tests_properties(case_${name} PROPERTIES LABELS "${C_LABEL}")
  endif()
  if(C_TIMEOUT)
    set_tests_properties(case_${name} PROPERTIES TIMEOUT ${C_TIMEOUT})
  endif()
endfunction()

# 1-D dry dam break vs Ritter (seed Table 1 goal for Riemann + B-spline: 0.92 % depth, 5.86 % speed).
swsph_case_test(dam_break_1d_dry dam_break_1d_dry/case.toml CHECKS
  "depth_mean_relative_error<0.0092" "speed_mean_relative_error<0.0586"
  "depth_mean_absolute_error<0.06" "speed_mean_absolute_error<0.07" "mass_relative_drift<1e-12")
# The front against Ritter's particle paths (the front particle against the exact path of the water it carries,
# systems/analytic/dam_break_solutions.hpp ritter_trajectory): within 2 spacings at 10-50 s, with no depth floor
# (the default min_depth = 1 mm) and the Riemann pressure over the pair's densities (the default riemann_weight =
# "pair"): -0.20 / -0.43 / -0.61 / -0.75 / -0.88 spacings, every particle within 0.88. With the seed's weight
# ("particle") the front pair's p* over the thin particle's own density pushes it ahead: +6.65 at 50 s (the
# case README).
swsph_case_test(dam_break_1d_dry_front dam_break_1d_dry/case.toml CHECKS
  "front_position_error_dx_t10<2" "front_position_error_dx_t10>-2" "front_position_error_dx_t20<2"
  "front_position_error_dx_t20>-2" "front_position_error_dx_t30<2" "front_position_error_dx_t30>-2"
  "front_position_error_dx_t40<2" "front_position_error_dx_t40>-2" "front_position_error_dx<2"
  "front_position_error_dx>-2" "position_max_error_dx<1.5" "position_mean_absolute_error_dx<0.5"
  "mass_relative_drift<1e-12")
# A 1-D reservoir draining over a hump (cases/hump_drain): with the default min_depth = 1 mm the crest depth falls to
# 0.068 m (2.3 % of d0) and the reservoir to 0.035 m above the crest (with the seed's Riemann weight 0.052 m, and
# the reservoir 0.11 m below the crest: its shoreline particle at the crest was not at rest); with the seed's fixed
# cap h <= 4 h0 (h_cap_factor = 4 alone) the crest holds at least 0.35 m of the 3 m reservoir while wet and the
# reservoir stops 0.18 m above the crest (the depth floor).
# One thread: 401 particles in 1-D, about 15 s (two threads on two loaded cores took 3 min).
# The crest's series against the quasi-steady weir law (reference weir_drain, from 50 s on): mean absolute error
# 0.021 m at 0.1 m spacing, falling with the spacing (0.0081 at 0.025, the validation run below, whose crest falls
# to 0.026 m = 0.0088 d0: below the issue's 0.01 d0).
swsph_case_test(hump_drain_min_depth hump_drain/case.toml ARGS --threads 1 CHECKS
  "crest_min_wet_depth_m<0.075" "reservoir_final_surface_m<2.05" "reservoir_final_surface_m>1.95"
  "weir_crest_depth_mean_absolute_error_m<0.03" "weir_crest_depth_final_m>0.011" "weir_crest_depth_final_m<0.013"
  "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(hump_drain_min_depth_dx0.025 hump_drain/case.toml LABEL validation ARGS --threads 1
  --set fluid[0].spacing=0.025 --set bed.spacing=0.025 CHECKS
  "crest_min_wet_depth_m<0.03" "weir_crest_depth_mean_absolute_error_m<0.01" "reservoir_final_surface_m>1.95"
  "reservoir_final_surface_m<2.05" "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(hump_drain hump_drain/case.toml ARGS --threads 1 --set numerics.h_cap_factor=4 CHECKS
  "crest_min_wet_depth_m>0.3" "reservoir_final_surface_m>2.1" "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(dam_break_1d_dry_lax_friedrichs dam_break_1d_dry/case.toml
  ARGS --set numerics.stabiliser=lax_friedrichs CHECKS
  "depth_mean_relative_error<0.015" "speed_mean_relative_error<0.06" "mass_relative_drift<1e-12")
swsph_case_test(dam_break_1d_dry_artificial_viscosity dam_break_1d_dry/case.toml
  ARGS --set numerics.stabiliser=artificial_viscosity CHECKS
  "depth_mean_relative_error<0.015" "speed_mean_relative_error<0.06" "mass_relative_drift<1e-12")
# 1-D wet dam break vs Stoker (seed Table 2: mean absolute errors 0.053-0.061; goal <= 0.06).
swsph_case_test(dam_break_1d_wet dam_break_1d_wet/case.toml CHECKS
  "depth_mean_absolute_error<0.06" "speed_mean_absolute_error<0.06"
  "depth_mean_absolute_error_t30<0.06" "speed_mean_absolute_error_t30<0.06"
  "shock_position_error_dx<1" "shock_position_error_dx>-1" "mass_relative_drift<1e-12")
# The same with the surface-gradient pressure: its weight from the steepest surface in the support keeps the
# balanced form off at the shock's foot (speed MAE 0.024, depth 0.028, shock +0.38 spacings; with each particle's own
# slope it was 0.072, 0.051 and +2.1: the blend, not conservative pairwise, moved the shock).
swsph_case_test(dam_break_1d_wet_surface_gradient dam_break_1d_wet/case.toml ARGS --set numerics.pressure=surface_gradient
  CHECKS "depth_mean_absolute_error<0.035" "speed_mean_absolute_error<0.03" "shock_position_error_dx<1"
  "shock_position_error_dx>-1" "mass_relative_drift<1e-12")
# Lake at rest over a hump: well-balanced to 1e-3 m and 1e-3 m/s, not growing.
swsph_case_test(lake_at_rest_hump lake_at_rest_hump/case.toml CHECKS
  "max_surface_deviation<1e-3" "max_speed<1e-3" "surface_deviation_growth<1.5" "mass_relative_drift<1e-12")
# Thacker basin: a coarse (100 m) quick run in the default suite, the case's 50 m run as a validation.
# At 100 m a few detached thin shoreline particles are flung far up the paraboloid (see the case README), so
# the coarse run's bed extends further out to keep them on the bed.
swsph_case_test(thacker_basin_coarse thacker_basin/case.toml
  ARGS --set fluid[0].spacing=100.0 --set bed.spacing=100.0 "--set" "bed.x=[-15000.0,25000.0]"
       "--set" "bed.y=[-15000.0,25000.0]" CHECKS
  "centre_depth_max_relative_error<0.03" "centre_speed_max_error<0.3" "min_depth>0" "mass_relative_drift<1e-12")
swsph_case_test(thacker_basin thacker_basin/case.toml LABEL validation CHECKS
  "centre_depth_max_relative_error<0.01" "centre_speed_max_error<0.1" "surface_plane_rms_residual<0.15"
  "min_depth>0" "mass_relative_drift<1e-12")

# 2-D dry-bed dam break with splitting: a short run in the default suite (splits happen, mass is conserved
# to round-off, no particle crosses a wall), the full runs as validations.
swsph_case_test(dbdb_short dbdb/case.toml ARGS --set time.end=0.3 CHECKS
  "particles_initial>4373" "particles_initial<4375" "splits_total>0" "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(dbdb dbdb/case.toml LABEL validation CHECKS
  "particles_initial>4373" "particles_initial<4375" "splits_total>0" "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(dbdb_dx0.010 dbdb/case_dx0.010.toml LABEL validation CHECKS
  "particles_initial>9800" "particles_initial<9802" "splits_total>0" "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(dbdb_dx0.005 dbdb/case_dx0.005.toml LABEL validation long TIMEOUT 3600 CHECKS
  "particles_initial>38800" "particles_initial<38802" "splits_total>0" "wall_crossings<0.5" "mass_relative_drift<1e-12")
# Box obstacle vs the MARIN gauges (goal at 0.01 m: NMAE <= 10 % for H2 and H4; see the case README for
# what is reached).
swsph_case_test(box_obstacle_short box_obstacle/case.toml ARGS --set time.end=0.5 CHECKS
  "particles_initial>12422" "particles_initial<12424" "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(box_obstacle box_obstacle/case.toml LABEL validation CHECKS
  "h4_nmae<0.10" "h2_nmae<0.15" "h1_nmae<0.15" "h3_nmae<0.15" "h2_arrival_error_s<0.1" "h2_arrival_error_s>-0.1"
  "wall_crossings<0.5" "mass_relative_drift<1e-12")
# The finer spacings (7 min and 2 h alone on 2 cores; the case README has the measured errors and wall times).
swsph_case_test(box_obstacle_dx0.005 box_obstacle/case_dx0.005.toml LABEL validation long TIMEOUT 7200 CHECKS
  "particles_initial>49445" "particles_initial<49447" "h4_nmae<0.10" "h2_nmae<0.15" "h1_nmae<0.15" "h3_nmae<0.15"
  "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(box_obstacle_dx0.002 box_obstacle/case_dx0.002.toml LABEL validation long TIMEOUT 21600 CHECKS
  "particles_initial>308114" "particles_initial<308116" "h4_nmae<0.10" "h2_nmae<0.15" "h1_nmae<0.15" "h3_nmae<0.15"
  "wall_crossings<0.5" "mass_relative_drift<1e-12")

# Open boundaries. Uniform channel flow at normal depth (goal: error <= 2 % over a long run, no clumping at
# the inlet) and subcritical flow over a hump against Bernoulli; mass_relative_drift is the balance error
# |M − (M0 + inflow − outflow)|/M0 there. Short runs in the default suite, the full ones as validations.
swsph_case_test(channel_uniform_short channel_uniform/case.toml
  ARGS --set time.end=5.0 --set reference.after=1.0 CHECKS
  "depth_max_rel_error<0.02" "discharge_mean_rel_error<0.02" "inlet_min_spacing_ratio>0.5" "inflow_mass>40"
  "outflow_mass>40" "wall_crossings<0.5" "mass_relative_drift<1e-12")
# The same with the surface-gradient pressure (the buffers' bed on each particle's bed plane, gradients.hpp):
# at 5 s depth max / mean error 0.022 / 0.015 %, discharge 0.029 % (symmetric: 0.097 / 0.059 / 0.10 %); over
# the full 60 s 0.025 / 0.0019 / 0.015 % (symmetric 0.25 / 0.15 / 0.062 %).
swsph_case_test(channel_uniform_surface_gradient_short channel_uniform/case.toml
  ARGS --set time.end=5.0 --set reference.after=1.0 --set numerics.pressure=surface_gradient CHECKS
  "depth_max_rel_error<0.0005" "depth_mean_rel_error<0.0003" "discharge_mean_rel_error<0.0006"
  "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(channel_uniform channel_uniform/case.toml LABEL validation CHECKS
  "depth_max_rel_error<0.02" "depth_mean_rel_error<0.01" "discharge_mean_rel_error<0.02"
  "inlet_min_spacing_ratio>0.5" "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(channel_hump_short channel_hump/case.toml ARGS --set time.end=10.0 --set time.output_interval=5.0
  CHECKS "depth_mean_rel_error<0.03" "inflow_mass>1e4" "wall_crossings<0.5" "mass_relative_drift<1e-12")
swsph_case_test(channel_hump channel_hump/case.toml LABEL validation CHECKS
  "depth_max_rel_error<0.03" "depth_mean_rel_error<0.01" "discharge_mean_rel_error<0.02"
  "inlet_min_spacing_ratio>0.5" "wall_crossings<0.5" "mass_relative_drift<1e-12")

# Particle merging downstream of the dbdb breach (the 0.005 m case file run at 0.015 m): merges happen, mass is
# conserved to round-off, no particle crosses a wall.
swsph_case_test(dbdb_merging_coarse dbdb/case_dx0.005_merging.toml
  ARGS --set fluid[0].spacing=0.015 --set bed.spacing=0.015 --set time.end=0.8 CHECKS
  "merges_total>100" "splits_total>0" "wall_crossings<0.5" "mass_relative_drift<1e-12")
# Supercritical inflow (depth and velocity imposed) and outflow (interior copied, its nominal 0.08 m ignored).
swsph_case_test(channel_supercritical channel_supercritical/case.toml CHECKS
  "depth_max_rel_error<0.02" "discharge_mean_rel_error<0.02" "inlet_min_spacing_ratio>0.5" "wall_crossings<0.5"
  "mass_relative_drift<1e-12")
# The box as an overtoppable bed block (see cases/box_obstacle/README.md): every gauge as good as or better
# than the solid box except H4 (within 0.2 points), mass exact, no wall crossing.
swsph_case_test(box_obstacle_bed_block box_obstacle/case_bed_block.toml LABEL validation CHECKS
  "h1_nmae<0.10" "h2_nmae<0.11" "h3_nmae<0.08" "h4_nmae<0.05" "wall_crossings<0.5" "mass_relative_drift<1e-12")
# The Malpasset dam break at 20 m over its real valley (cases/malpasset/README.md), 4000 s. The issue-13 goals
# (maximum-surface MAE <= 2.5 m on the scale-model gauges S6-S14, arrival within 10 % on average) are met at
# 10 m (malpasset_10m below: 2.33 m, 8.6 %), not at 20 m, so these two pin the 20 m figures measured on
# 2026-12-24/25 (2.60 m and 13.5 % without splitting; 2.54 m and 10.2 % with it) with a small margin, to show a
# regression; mass exact, no wall crossing, no lost water. About 10 minutes on one loaded core, so
# `validation;long`.
swsph_case_test(malpasset malpasset/case.toml LABEL validation long TIMEOUT 7200 CHECKS
  "model_gauges_max_surface_mae_m<2.7" "model_gauges_arrival_mean_relative_error<0.14" "wall_crossings<0.5"
  "lost_particles<0.5" "mass_relative_drift<1e-12")
# The same with splitting in the valley (case_split.toml, 2400 s, 13 370 -> 62 150 particles; several times the
# cost of the case above).
swsph_case_test(malpasset_split malpasset/case_split.toml LABEL validation long TIMEOUT 14400 CHECKS
  "model_gauges_max_surface_mae_m<2.6" "model_gauges_arrival_mean_relative_error<0.105" "wall_crossings<0.5"
  "lost_particles<0.5" "mass_relative_drift<1e-12")

# The same at 10 m (case_10m.toml: 4x the particles, about 2x the steps).
swsph_case_test(malpasset_10m malpasset/case_10m.toml LABEL validation long TIMEOUT 14400 CHECKS
  "model_gauges_max_surface_mae_m<2.5" "model_gauges_arrival_mean_relative_error<0.10" "wall_crossings<0.5"
  "lost_particles<0.5" "mass_relative_drift<1e-12")

# Stress suite (ctest -L stress; issue 14): set-ups that once let water through walls or lost it. Each runs under
# every backend and must show no wall crossing, no lost particle and a mass balance <= 1e-12 (and exit 0: a run
# that loses water exits 4). All of them are in the default suite (about 25 s together on 2 threads).
function(swsph_stress_test name case)
  cmake_parse_arguments(S "" "" "LABEL;ARGS;CHECKS" ${ARGN})
  foreach(backend serial openmp tbb)
    swsph_case_test(stress_${name}_${backend} ../tests/data/stress/${case} LABEL stress ${S_LABEL}
      ARGS --backend ${backend} --threads 2 ${S_ARGS} CHECKS
      "wall_crossings<0.5" "lost_particles<0.5" "mass_relative_drift<1e-12" ${S_CHECKS})
  endforeach()
endfunction()
# A 1-D reservoir sloshing between two walls over a hump for 60 s (2 s per run).
swsph_stress_test(reservoir_1d reservoir_1d.toml)
# A 0.02 m layer at 0.05 m spacing through a gated flume to its closed end wall (1 s per run).
swsph_stress_test(thin_flume thin_flume.toml)
# Splitting next to walls and sharp corners: a splitting zone touching the tank, a rotated building, a concave
# corner and a thin wall block (0.8 s, 366 splits; 3-5 s per run).
swsph_stress_test(split_obstacles split_obstacles.toml CHECKS "splits_total>100")
# Still water in a closed box (flat bed, 10 s, under a second per run): max |u| measured 5.5e-6 m/s; 1.1e-2 m/s
# with the images and wall spacing of main 23e5277 (the corners started at 1.7 m/s²).
swsph_stress_test(still_lake_box still_lake_box.toml CHECKS "max_speed<1e-4")
# A lake at rest on a sloping shore, 2-D and 1-D (10 s, under a second per run), with fitted masses and the
# surface-gradient pressure: max |u| measured 4.6e-6 m/s (2-D) and 1.6e-6 m/s (1-D); with the symmetric pressure
# 0.15 and 0.069 m/s (the edge column climbs the beach).
swsph_stress_test(sloping_shore sloping_shore.toml CHECKS "max_speed<1e-3" "max_surface_deviation<1e-3")
swsph_stress_test(sloping_shore_1d sloping_shore_1d.toml CHECKS "max_speed<1e-3" "max_surface_deviation<1e-3")

# With numerics.canonical_order the answer does not depend on the store's order (the pair passes sum each
# particle's neighbours in id order, splitting issues ids in id order): DBDB with splitting, cell-sorted every step against never sorted, every
# column of every particle of every frame bit for bit (run_same_answer.py with one rank each).
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter)
add_test(NAME case_dbdb_store_order COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_same_answer.py -
         $<TARGET_FILE:swsph> ${CASES}/dbdb/case.toml ${CMAKE_CURRENT_BINARY_DIR}/dbdb_store_order 1
         --set time.end=0.3 --set output.columns=[] --set numerics.canonical_order=true --set numerics.sort_every=1
         --second-set numerics.sort_every=0
         --second-set numerics.sort_displacement=0 --second-set numerics.sort_new_fraction=1)
set_tests_properties(case_dbdb_store_order PROPERTIES PROCESSORS 2 TIMEOUT 300)
# The same with open boundaries (buffer lists, the buffer states' sums, the new fluid's templates, the leaving
# fluid and the buffer's own decisions in id order): the uniform channel for 0.5 s, about 120 particles in and out
# at each end, the fluid and the buffer sets cell-sorted every step against never.
add_test(NAME case_channel_uniform_store_order COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/run_same_answer.py -
         $<TARGET_FILE:swsph> ${CASES}/channel_uniform/case.toml ${CMAKE_CURRENT_BINARY_DIR}/channel_uniform_store_order 1
         --set time.end=0.5 --set time.output_interval=0.25 --set output.columns=[] --set numerics.canonical_order=true
         --set numerics.sort_every=1 --second-set numerics.sort_every=0
         --second-set numerics.sort_displacement=0 --second-set numerics.sort_new_fraction=1)
set_tests_properties(case_channel_uniform_store_order PROPERTIES PROCESSORS 2 TIMEOUT 300)
