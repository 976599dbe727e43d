# Physics and bookkeeping systems, one folder per stage.
add_library(swsph_systems STATIC
  analytic/dam_break_solutions.cpp
  bed_interpolation/bed_interpolation.cpp
  boundaries/buffer_view.cpp
  boundaries/open_boundary_exchange.cpp
  boundaries/open_boundary_motion.cpp
  boundaries/open_boundary_state.cpp
  boundaries/virtual_images.cpp
  boundaries/wall_crossing_check.cpp
  boundaries/wall_grid.cpp
  cell_sort/cell_sort.cpp
  commands/apply_commands.cpp
  depth_newton/depth_newton.cpp
  fluxes/internal_forces.cpp
  gradients/gradients.cpp
  integration/leapfrog.cpp
  kernels/kernels.cpp
  merging/particle_merging.cpp
  neighbour_search/neighbour_search.cpp
  output/atomic_file.cpp
  output/field_output.cpp
  output/raster_output.cpp
  output/shepard_sampler.cpp
  output/vtu_writer.cpp
  setup/case_file.cpp
  setup/initial_particles.cpp
  solver/simulation.cpp
  solver/solver_settings.cpp
  sources/bed_sources.cpp
  splitting/particle_splitting.cpp
  timestep/cfl_timestep.cpp
  validation/case_metrics.cpp)
target_link_libraries(swsph_systems PUBLIC swsph_engine Eigen3::Eigen tomlplusplus::tomlplusplus spdlog::spdlog)
add_subdirectory(plugins)
