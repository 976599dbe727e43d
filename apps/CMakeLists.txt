# Applications: the swsph command-line tool, built as build/apps/swsph (the README's path).
add_subdirectory(swsph swsph_build)
