# Plug-ins: one folder each, built with swsph_add_plugin (cmake/swsph_helpers.cmake).
add_subdirectory(example)
add_subdirectory(pollutant)
