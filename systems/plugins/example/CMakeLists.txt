# The copy-me example plug-in.
swsph_add_plugin(example example_plugin.cpp)
target_link_libraries(swsph_plugin_example PUBLIC swsph_systems)
