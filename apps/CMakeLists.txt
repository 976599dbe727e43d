# Applications: the swsph command-line tool.
add_subdirectory(swsph)
