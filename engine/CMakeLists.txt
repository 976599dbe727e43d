# The engine: particle store, cell grid, access declarations, pipeline, schedulers, profiler.
add_library(swsph_engine STATIC
  access.cpp cell_grid.cpp checkpoint_io.cpp parallel.cpp particle_store.cpp pipeline.cpp profiler.cpp
  pipeline_recipe.cpp scheduler.cpp scheduler_tbb.cpp step_context.cpp system_registry.cpp world.cpp)
target_link_libraries(swsph_engine PUBLIC swsph_options TBB::tbb OpenMP::OpenMP_CXX PRIVATE ZLIB::ZLIB)
