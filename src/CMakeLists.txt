# One library per job; the command-line front end sits on top.
add_subdirectory(numerics)
add_subdirectory(io)
add_subdirectory(cli)
add_subdirectory(components)
add_subdirectory(cycle)
add_subdirectory(vehicle)
