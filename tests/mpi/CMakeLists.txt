# Tests of distributed runs, started through mpirun on 2 and 4 ranks (--oversubscribe: this machine has 2
# cores); label `mpi`. Only in a build with SWSPH_MPI.
if(NOT SWSPH_MPI)
  return()
endif()

# swsph_mpi_environment(VAR): the environment mpirun needs here (root in containers, one thread per rank).
set(SWSPH_MPI_ENV "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMP_NUM_THREADS=1;OMPI_MCA_rmaps_base_oversubscribe=1")

add_executable(test_comm_mpi test_comm_mpi.cpp)
target_link_libraries(test_comm_mpi PRIVATE doctest::doctest swsph_engine)
target_include_directories(test_comm_mpi PRIVATE ${PROJECT_SOURCE_DIR}/tests)
foreach(np 2 4)
  add_test(NAME test_comm_mpi_np${np} COMMAND ${SWSPH_MPIEXEC} -np ${np} --oversubscribe $<TARGET_FILE:test_comm_mpi>)
  set_tests_properties(test_comm_mpi_np${np} PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" PROCESSORS 2 LABELS mpi TIMEOUT 120)
endforeach()

# A rank that fails ends the whole run with its status and message instead of leaving the others waiting.
add_executable(test_rank_death test_rank_death.cpp)
target_link_libraries(test_rank_death PRIVATE swsph_engine)
add_test(NAME mpi_rank_death COMMAND ${CMAKE_COMMAND} -DEXE=${SWSPH_MPIEXEC}
         "-DARGS=-np;2;--oversubscribe;$<TARGET_FILE:test_rank_death>" "-DREGEX=rank 1 failed on purpose"
         -P ${PROJECT_SOURCE_DIR}/tests/apps/expect_failure.cmake)
set_tests_properties(mpi_rank_death PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" LABELS mpi TIMEOUT 60)

# The set-up of bundled cases split among 2 and 4 ranks: every particle owned once, every halo complete.
function(swsph_decompose_test name np case max_imbalance)
  add_test(NAME ${name} COMMAND ${CMAKE_COMMAND} -DMPIEXEC=${SWSPH_MPIEXEC} -DNP=${np} -DSWSPH=$<TARGET_FILE:swsph>
           -DCASE=${PROJECT_SOURCE_DIR}/cases/${case}/case.toml -DOUT=${CMAKE_CURRENT_BINARY_DIR}/${name}
           -DMAX_IMBALANCE=${max_imbalance} "-DARGS=${ARGN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/check_decompose.cmake)
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" LABELS mpi PROCESSORS 2 TIMEOUT 300)
endfunction()
swsph_decompose_test(mpi_decompose_dbdb_np2 2 dbdb 0.10)
swsph_decompose_test(mpi_decompose_dbdb_np4_hilbert 4 dbdb 0.10 --method;hilbert)
swsph_decompose_test(mpi_decompose_box_np3_neighbours 3 box_obstacle 0.10 --weight;neighbours)
swsph_decompose_test(mpi_decompose_dam_break_1d_np2 2 dam_break_1d_dry 0.10)

# Commands other than run, decompose and info are refused on several ranks (exit 2), naming them. (A plug-in not
# marked `distributed` is refused too: test_simulation_plugins; every built-in one runs over MPI.)
add_test(NAME mpi_bench_refused COMMAND ${CMAKE_COMMAND} -DEXE=${SWSPH_MPIEXEC}
         "-DARGS=-np;2;--oversubscribe;$<TARGET_FILE:swsph>;bench;${PROJECT_SOURCE_DIR}/cases/dbdb/case.toml"
         "-DREGEX=only run, decompose and info run over several MPI ranks" -P ${PROJECT_SOURCE_DIR}/tests/apps/expect_failure.cmake)
set_tests_properties(mpi_bench_refused PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" LABELS mpi TIMEOUT 60)

# The same answer on 1 and NP ranks (tests/cases/run_same_answer.py; the one-rank run with
# numerics.canonical_order, which a distributed run always uses): every column of every particle of every frame
# bit for bit, the mass balance byte for byte, gauges and metrics to round-off.
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter)
function(swsph_same_answer_test name np case)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/cases/run_same_answer.py
           ${SWSPH_MPIEXEC} $<TARGET_FILE:swsph> ${PROJECT_SOURCE_DIR}/cases/${case} ${CMAKE_CURRENT_BINARY_DIR}/${name}
           ${np} --set output.columns=[] --set numerics.canonical_order=true ${ARGN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" LABELS mpi PROCESSORS 2 TIMEOUT 300)
endfunction()
swsph_same_answer_test(mpi_run_dbdb_np2 2 dbdb/case.toml --drop-table splitting --set time.end=0.1
                       --set time.output_interval=0.05)
swsph_same_answer_test(mpi_run_dbdb_np4 4 dbdb/case.toml --drop-table splitting --set time.end=0.05
                       --set time.output_interval=0.025)
# The surface-gradient pressure (its surface gradient reads the bed elevation of halo neighbours).
swsph_same_answer_test(mpi_run_dbdb_surface_gradient_np2 2 dbdb/case.toml --drop-table splitting --set time.end=0.1
                       --set time.output_interval=0.05 --set numerics.pressure=surface_gradient)
# Splitting and merging over MPI: the daughters' ids those one rank issues, pairs across ranks merged by the
# survivor's owner, depth_newton's rounds of list growth taken together (DBDB splits from the first step; the
# merge zone of merging_downstream.toml, just past the dam wall, merges daughters from about 0.05 s). On 2 ranks
# the cut runs along the breach's axis, through the front: a grown support there crosses the cut beyond the
# halo radius (which covers the search h only), and the halo is extended within the step (engine::extend_halo,
# run_summary.json's halo_extensions > 0, required here).
swsph_same_answer_test(mpi_run_dbdb_split_np2 2 dbdb/case.toml --set time.end=0.15 --set time.output_interval=0.05
                       --expect-halo-extensions yes)
swsph_same_answer_test(mpi_run_dbdb_split_merge_np2 2 dbdb/case.toml --append ${CMAKE_CURRENT_SOURCE_DIR}/merging_downstream.toml
                       --set time.end=0.2 --set time.output_interval=0.1)
swsph_same_answer_test(mpi_run_dbdb_split_merge_np4 4 dbdb/case.toml --append ${CMAKE_CURRENT_SOURCE_DIR}/merging_downstream.toml
                       --set time.end=0.1 --set time.output_interval=0.05)
# Rebalancing (engine/load_balance.hpp), checked every 4 steps with a 5 % threshold so that the fluid is
# repartitioned several times: a block of water sliding across the set-up's cut on 2 ranks (by particles;
# tests/mpi/moving_block.toml, the imbalance grows by about 0.07 in 4 steps), and DBDB with splitting on 4
# ranks (by neighbours: split daughters weighed by the mean); the block also cut by the Hilbert curve. The same
# answer as one rank, rebalances > 0, and
# every rebalance leaving an imbalance at most the threshold; the block's halo both kept between steps and chosen
# again (after migrations and rebalances).
swsph_same_answer_test(mpi_run_moving_block_rebalance_np2 2 ../tests/mpi/moving_block.toml
                       --set mpi.rebalance_every=4 --set mpi.rebalance_threshold=0.05 --expect-rebalances 0.05
                       --expect-halo-kept yes)
swsph_same_answer_test(mpi_run_moving_block_hilbert_np2 2 ../tests/mpi/moving_block.toml --set mpi.decomposition=hilbert
                       --set mpi.rebalance_every=4 --set mpi.rebalance_threshold=0.05 --expect-rebalances 0.05)
swsph_same_answer_test(mpi_run_dbdb_rebalance_np4 4 dbdb/case.toml --set time.end=0.1 --set time.output_interval=0.05
                       --set mpi.rebalance_every=4 --set mpi.rebalance_threshold=0.05 --set mpi.balance_by=neighbours
                       --expect-rebalances 0.05)
# The example plug-in over MPI (pointwise, in phase output: each rank's owned particles), with splitting: the
# example_froude column of every particle bit for bit.
swsph_same_answer_test(mpi_run_example_plugin_np2 2 dbdb/case.toml --set time.end=0.1 --set time.output_interval=0.05
                       "--set" "plugins=[\"example\"]")
# A plug-in over MPI (the pollutant): its system reads the halo copied again after the drift. On 2 ranks with a
# diffusivity that takes several sub-steps a flow step (the halo's concentration refreshed between them) and the
# patch on the cut between the ranks; on 4 ranks the case as it is.
swsph_same_answer_test(mpi_run_pollutant_patch_np2 2 pollutant_patch/case.toml --set time.end=0.1 --set time.output_interval=0.05
                       --set plugin.pollutant.diffusivity=0.2 "--set" "plugin.pollutant.patch_centre=[2.5,0.5]"
                       --set plugin.pollutant.patch_sigma=0.3)
swsph_same_answer_test(mpi_run_pollutant_patch_np4 4 pollutant_patch/case.toml --set time.end=0.1 --set time.output_interval=0.05)
# Open boundaries over MPI: the buffer set replicated, the fluid near the boundaries gathered in id order for the
# buffer states and the exchange, new fluid numbered over the ranks (open_boundary_exchange.hpp). The channel
# case for 0.5 s: about 120 particles enter and leave at each end, on 2 and 4 ranks (cuts across the channel).
swsph_same_answer_test(mpi_run_channel_uniform_np2 2 channel_uniform/case.toml --set time.end=0.5
                       --set time.output_interval=0.25)
swsph_same_answer_test(mpi_run_channel_uniform_np4 4 channel_uniform/case.toml --set time.end=0.5
                       --set time.output_interval=0.25)
# The same with the surface-gradient pressure (buffers in the surface gradient on each fluid particle's bed plane).
swsph_same_answer_test(mpi_run_channel_uniform_surface_gradient_np2 2 channel_uniform/case.toml --set time.end=0.5
                       --set time.output_interval=0.25 --set numerics.pressure=surface_gradient)
# The supercritical channel (depth and velocity imposed, a flat bed without bed particles: new fluid takes the
# bed's values), 0.5 s: about 500 particles through each end.
swsph_same_answer_test(mpi_run_channel_supercritical_np2 2 channel_supercritical/case.toml --set time.end=0.5
                       --set time.output_interval=0.25)
# Over a cosine hump with bed particles (new fluid takes its bed from bed_interpolation), 1 s: about 110
# particles through each end.
swsph_same_answer_test(mpi_run_channel_hump_np2 2 channel_hump/case.toml --set time.end=1.0
                       --set time.output_interval=0.5)
# A wide short channel (tests/mpi/wide_channel.toml, 5000 particles) whose rank cuts cross both boundaries: the
# buffer states, the new fluid's templates and the leaving fluid come from several ranks.
swsph_same_answer_test(mpi_run_wide_channel_np2 2 ../tests/mpi/wide_channel.toml)
swsph_same_answer_test(mpi_run_wide_channel_np4 4 ../tests/mpi/wide_channel.toml --expect-halo-kept yes)
# The box obstacle keeps its halo between steps (mpi.halo_margin 0.1, engine/halo_exchange.hpp: the rows chosen
# 10 % wider, sent again while they cover, also across the cell sorts) and chooses it again when rows migrate or
# the reach outgrows it: both are required here (run_summary.json; with the Hilbert curve: bisection's halo is
# chosen once on this case, below). With mpi.halo_margin = 0 it is chosen every step; the same answer either way.
swsph_same_answer_test(mpi_run_box_obstacle_np2 2 box_obstacle/case.toml --set time.end=0.06
                       --set time.output_times=[] --set mpi.decomposition=hilbert --expect-halo-kept yes)
swsph_same_answer_test(mpi_run_box_obstacle_rebuilt_np2 2 box_obstacle/case.toml --set time.end=0.06
                       --set time.output_times=[] --set mpi.halo_margin=0)
# Bisection (the default) on the same case (123 lattice columns, the weighted median on column 62): the cut
# runs between two columns (engine::place_bisection_cut), so no row lies on it and none crosses it by round-off;
# the halo is kept in every build after the first (a cut through the column sent 106 rows across in 30 steps and kept no halo).
swsph_same_answer_test(mpi_run_box_obstacle_bisection_np2 2 box_obstacle/case.toml --set time.end=0.06
                       --set time.output_times=[] --set mpi.decomposition=bisection
                       --expect-migrated-rows-at-most 0 --expect-halo-kept-steps-at-least 30)
# The same to 0.3 s, cut again every 20 steps (threshold 0: 7 rebalances) while the water near the cut moves: the
# new cuts too lie between columns, so still no row crosses one (Zoltan's RCB with AVERAGE_CUTS=1 and
# RCB_RECTILINEAR_BLOCKS=1 put them inside the moving columns: 572 rows migrated, the halo chosen 82 times).
swsph_same_answer_test(mpi_run_box_obstacle_bisection_rebalanced_np2 2 box_obstacle/case.toml --set time.end=0.3
                       --set time.output_times=[] --set mpi.decomposition=bisection --set mpi.rebalance_every=20
                       --set mpi.rebalance_threshold=0 --expect-rebalances 0.05 --expect-migrated-rows-at-most 0)

# Checkpoints over MPI (tests/cases/run_restart_same_answer.py): a run checkpointed at T1 on FIRST ranks and
# restarted from it on each of the THEN rank counts to T2 gives the straight run's answer, every column of every
# frame bit for bit, the mass balance byte for byte and the counts over the whole run (splits_total,
# particles_initial, the open boundaries' inflow and outflow). DBDB splits from the first step; the channel
# moves particles through both open boundaries (its buffer sets and their numbering carried).
function(swsph_restart_test name case first t1 t2)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/cases/run_restart_same_answer.py
           ${SWSPH_MPIEXEC} $<TARGET_FILE:swsph> ${PROJECT_SOURCE_DIR}/cases/${case} ${CMAKE_CURRENT_BINARY_DIR}/${name}
           ${first} ${t1} ${t2} ${ARGN} --set output.columns=[] --set numerics.canonical_order=true)
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" LABELS mpi PROCESSORS 2 TIMEOUT 300)
endfunction()
# DBDB rebalances by neighbours every 4 steps (3 times on 4 ranks after the restart: the weights read the
# restored lists through the build ids).
swsph_restart_test(mpi_restart_dbdb_split_2_to_1_4 dbdb/case.toml 2 0.06 0.12 1 4 --set time.output_interval=0.03
                   --set mpi.rebalance_every=4 --set mpi.rebalance_threshold=0.05 --set mpi.balance_by=neighbours)
swsph_restart_test(mpi_restart_channel_uniform_1_to_2 channel_uniform/case.toml 1 0.2 0.4 2
                   --set time.output_interval=0.1)
swsph_restart_test(mpi_restart_channel_uniform_2_to_4 channel_uniform/case.toml 2 0.2 0.4 4
                   --set time.output_interval=0.1)
# The pollutant's sub-steps read the halo again after the drift (halo_copy: the rows of the last build, which
# the restart rebuilds from the stored lists).
swsph_restart_test(mpi_restart_pollutant_patch_2_to_3 pollutant_patch/case.toml 2 0.05 0.1 3
                   --set time.output_interval=0.05 --set plugin.pollutant.diffusivity=0.2
                   "--set" "plugin.pollutant.patch_centre=[2.5,0.5]" --set plugin.pollutant.patch_sigma=0.3)

# Particle files over MPI (tests/cases/check_pvtu.py): fluid_NNNN.pvtu naming one piece per rank, whose
# particles together are those of the one-rank fluid_NNNN.vtu, every array byte for byte; fluid.pvd lists them.
function(swsph_pvtu_test name np case)
  add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/cases/check_pvtu.py
           ${SWSPH_MPIEXEC} $<TARGET_FILE:swsph> ${PROJECT_SOURCE_DIR}/cases/${case} ${CMAKE_CURRENT_BINARY_DIR}/${name}
           ${np} --set output.columns=[] --set numerics.canonical_order=true ${ARGN})
  set_tests_properties(${name} PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" LABELS mpi PROCESSORS 2 TIMEOUT 300)
endfunction()
swsph_pvtu_test(mpi_pvtu_dbdb_split_np3 3 dbdb/case.toml --set time.end=0.04 --set time.output_interval=0.02)

# A bad checkpoint (corrupt, truncated, none, missing, another case's) restarted on 2 ranks: an error naming
# the file on every rank, a non-zero exit, no hang (tests/mpi/check_restart_errors.py).
add_test(NAME mpi_restart_bad_checkpoint COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_restart_errors.py
         ${SWSPH_MPIEXEC} $<TARGET_FILE:swsph> ${PROJECT_SOURCE_DIR}/cases ${CMAKE_CURRENT_BINARY_DIR}/mpi_restart_bad_checkpoint 2)
set_tests_properties(mpi_restart_bad_checkpoint PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" LABELS mpi PROCESSORS 2 TIMEOUT 300)

# SIGTERM to one rank of two stops both after the same step with one checkpoint, which restarts on one rank
# (tests/mpi/check_mpi_signal.py).
add_test(NAME mpi_signal_checkpoint COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_mpi_signal.py
         ${SWSPH_MPIEXEC} $<TARGET_FILE:swsph> ${PROJECT_SOURCE_DIR}/cases ${CMAKE_CURRENT_BINARY_DIR}/mpi_signal_checkpoint 2)
set_tests_properties(mpi_signal_checkpoint PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" LABELS mpi PROCESSORS 2 TIMEOUT 300)

# A bad case on several ranks: a message naming the file, a non-zero exit, no hang.
add_test(NAME mpi_decompose_bad_case COMMAND ${CMAKE_COMMAND} -DEXE=${SWSPH_MPIEXEC}
         "-DARGS=-np;2;--oversubscribe;$<TARGET_FILE:swsph>;decompose;${CMAKE_CURRENT_BINARY_DIR}/no_such_case.toml"
         "-DREGEX=no_such_case.toml" -P ${PROJECT_SOURCE_DIR}/tests/apps/expect_failure.cmake)
set_tests_properties(mpi_decompose_bad_case PROPERTIES ENVIRONMENT "${SWSPH_MPI_ENV}" LABELS mpi TIMEOUT 60)
