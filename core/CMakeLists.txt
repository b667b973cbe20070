# The bottom of the dependency picture (docs/architecture.md).
add_subdirectory(geometry)
add_subdirectory(io)
