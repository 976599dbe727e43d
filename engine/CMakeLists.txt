# The engine: particle store, cell grid, access declarations, pipeline, schedulers, profiler.
add_library(swsph_engine STATIC
  access.cpp cell_grid.cpp checkpoint_io.cpp comm.cpp decomposition.cpp decomposition_bisection.cpp parallel.cpp particle_store.cpp
  halo_exchange.cpp load_balance.cpp particle_store_packing.cpp partition_cells.cpp pipeline.cpp profiler.cpp row_exchange.cpp
  pipeline_recipe.cpp scheduler.cpp scheduler_tbb.cpp step_context.cpp system_registry.cpp world.cpp)
target_link_libraries(swsph_engine PUBLIC swsph_options TBB::tbb OpenMP::OpenMP_CXX PRIVATE ZLIB::ZLIB)
if(SWSPH_MPI)
  # MPI and Zoltan stay inside the engine: only engine sources include <mpi.h> or <zoltan.h>.
  target_sources(swsph_engine PRIVATE comm_mpi.cpp decomposition_zoltan.cpp)
  target_compile_definitions(swsph_engine PRIVATE SWSPH_HAVE_MPI)
  target_include_directories(swsph_engine PRIVATE ${Zoltan_INCLUDE_DIRS})
  target_link_libraries(swsph_engine PRIVATE MPI::MPI_CXX ${Zoltan_LIBRARIES})
endif()
