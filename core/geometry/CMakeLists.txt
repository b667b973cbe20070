# evg::core: geometry types (cameras, rigs, poses, images, grids, match curves, the colour
# gamma curve, a bitmap font for picture keys). Eigen only.
evg_module(core
  SOURCES src/camera.cpp src/rig.cpp src/pose.cpp src/grid.cpp src/error.cpp src/match_curve.cpp
          src/text.cpp src/colour_gamma.cpp
  PUBLIC Eigen3::Eigen)
