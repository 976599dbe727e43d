# doctest suite: one executable per test file, mirroring the source tree. Backend-templated tests are
# registered at 1 and 2 threads.
add_library(swsph_test_main STATIC test_main.cpp)
target_link_libraries(swsph_test_main PUBLIC doctest::doctest swsph_options)

swsph_add_test(test_particle_store engine/test_particle_store.cpp)
swsph_add_test(test_pipeline engine/test_pipeline.cpp)
swsph_add_test(test_cell_grid engine/test_cell_grid.cpp THREADS 1 2)
swsph_add_test(test_schedulers engine/test_schedulers.cpp THREADS 1 2)
swsph_add_test(test_profiler engine/test_profiler.cpp)
swsph_add_test(test_neighbour_search systems/test_neighbour_search.cpp THREADS 1 2)

add_subdirectory(apps)
add_subdirectory(cases)
swsph_add_test(test_kernels systems/test_kernels.cpp)
swsph_add_test(test_dam_break_solutions systems/test_dam_break_solutions.cpp)
swsph_add_test(test_bed_interpolation systems/test_bed_interpolation.cpp THREADS 1 2)
swsph_add_test(test_depth_newton systems/test_depth_newton.cpp THREADS 1 2)
swsph_add_test(test_gradients systems/test_gradients.cpp THREADS 1 2)
swsph_add_test(test_internal_forces systems/test_internal_forces.cpp THREADS 1 2)
swsph_add_test(test_lake_at_rest_balance systems/test_lake_at_rest_balance.cpp THREADS 1 2)
swsph_add_test(test_leapfrog_timestep systems/test_leapfrog_timestep.cpp THREADS 1 2)
swsph_add_test(test_vtu_writer systems/test_vtu_writer.cpp)
swsph_add_test(test_raster_output systems/test_raster_output.cpp THREADS 1 2)
