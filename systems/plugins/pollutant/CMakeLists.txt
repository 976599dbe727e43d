# The pollutant plug-in: a passive concentration carried by the flow and diffused.
swsph_add_plugin(pollutant pollutant_plugin.cpp pollutant_transport.cpp)
target_link_libraries(swsph_plugin_pollutant PUBLIC swsph_systems)
