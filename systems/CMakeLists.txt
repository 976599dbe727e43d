# Physics and bookkeeping systems, one folder per stage.
add_library(swsph_systems STATIC
  analytic/dam_break_solutions.cpp
  cell_sort/cell_sort.cpp
  commands/apply_commands.cpp
  kernels/kernels.cpp
  neighbour_search/neighbour_search.cpp
  setup/case_file.cpp
  setup/initial_particles.cpp)
target_link_libraries(swsph_systems PUBLIC swsph_engine tomlplusplus::tomlplusplus spdlog::spdlog)
