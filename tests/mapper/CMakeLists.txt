# Tests mirror the mapper's stages: one folder per stage library.
add_subdirectory(stereo)
add_subdirectory(calibrate)
add_subdirectory(evidence)
add_subdirectory(map)
add_subdirectory(colour)
add_subdirectory(views)
add_subdirectory(export)
add_subdirectory(learn)
