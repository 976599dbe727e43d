# Applications, built into build/apps (the README's paths): the swsph command-line tool and the
# custom_pipeline example (a step pipeline composed by hand).
add_subdirectory(swsph swsph_build)
add_subdirectory(custom_pipeline custom_pipeline_build)
