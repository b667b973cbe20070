# evg::io: the on-disk contract (data set, grid, colour, calibration and ranges files, images).
# OpenImageIO, libpng and JSON stay private.
evg_module(io
  SOURCES src/image_io.cpp src/grid_io.cpp src/dataset_io.cpp src/json_geometry.cpp
          src/atomic_file.cpp src/staged_output.cpp src/calibration_io.cpp
          src/ranges_io.cpp src/read_limits.cpp src/trajectory_io.cpp
          src/pose_noise_spec.cpp src/png_writer.cpp
  PUBLIC evg::core
  PRIVATE OpenImageIO::OpenImageIO PNG::PNG nlohmann_json::nlohmann_json)
