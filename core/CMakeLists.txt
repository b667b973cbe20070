# evg::core: geometry types (cameras, rigs, poses, images, grids). Eigen only.
evg_module(core
  SOURCES src/camera.cpp src/rig.cpp src/pose.cpp src/grid.cpp src/error.cpp
  PUBLIC Eigen3::Eigen)

# evg::io: the on-disk contract (dataset, grid files, images). OpenImageIO and JSON stay private.
evg_module(io
  SOURCES src/image_io.cpp src/grid_io.cpp src/dataset_io.cpp src/json_geometry.cpp src/atomic_file.cpp
          src/calibration_io.cpp
  PUBLIC evg::core
  PRIVATE OpenImageIO::OpenImageIO nlohmann_json::nlohmann_json)
