# Physics and bookkeeping systems, one folder per stage.
add_library(swsph_systems STATIC
  analytic/dam_break_solutions.cpp
  analytic/weir_drain.cpp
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
  neighbour_search/big_target_pairs.cpp
  neighbour_search/halo_pair_completion.cpp
  output/atomic_file.cpp
  output/column_access.cpp
  output/field_output.cpp
  output/flood_maps.cpp
  output/setup_map.cpp
  output/output_frames.cpp
  output/particle_csv.cpp
  output/raster_output.cpp
  output/run_progress.cpp
  output/shepard_sampler.cpp
  output/vtu_writer.cpp
  setup/case_file.cpp
  setup/case_reader/bed_table.cpp
  setup/case_reader/consistency_checks.cpp
  setup/case_reader/duplicate_checks.cpp
  setup/case_reader/fluid_wall_tables.cpp
  setup/case_reader/key_reference.cpp
  setup/case_reader/open_boundary_tables.cpp
  setup/case_reader/plugin_tables.cpp
  setup/case_reader/run_tables.cpp
  setup/case_reader/table_reader.cpp
  setup/case_reader/terrain.cpp
  setup/case_reader/vector_keys.cpp
  setup/case_reader/zone_tables.cpp
  setup/geometry/clipping.cpp
  setup/geometry/lattice.cpp
  setup/geometry/polygon.cpp
  setup/geometry/segment_index.cpp
  setup/initial_particles.cpp
  solver/run_extension.cpp
  solver/simulation.cpp
  solver/zone_text.cpp
  solver/initial_depth_fit.cpp
  solver/checkpoint.cpp
  solver/distributed_run.cpp
  solver/memory_estimate.cpp
  solver/solver_settings.cpp
  sources/bed_sources.cpp
  splitting/particle_splitting.cpp
  timestep/cfl_timestep.cpp
  validation/case_metrics.cpp
  validation/case_metrics_gauges.cpp
  validation/case_metrics_references.cpp)
target_link_libraries(swsph_systems PUBLIC swsph_engine Eigen3::Eigen tomlplusplus::tomlplusplus spdlog::spdlog
  nlohmann_json::nlohmann_json)
target_link_libraries(swsph_systems PRIVATE Boost::headers swsph_setup_gdal swsph_output_gdal)
# The only code that includes GDAL: raster and vector (OGR) reading of the set-up (its headers are GDAL-free).
add_library(swsph_setup_gdal STATIC setup/raster/raster_grid.cpp setup/raster/valid_area.cpp
            setup/vector/vector_file.cpp)
target_link_libraries(swsph_setup_gdal PUBLIC swsph_options PRIVATE GDAL::GDAL)
# The only output code that includes GDAL: GeoTIFF / ESRI ASCII flood maps (its header is GDAL-free).
add_library(swsph_output_gdal STATIC output/geotiff.cpp)
target_link_libraries(swsph_output_gdal PUBLIC swsph_options PRIVATE GDAL::GDAL)
add_subdirectory(plugins)
