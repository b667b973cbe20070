# evg::training: the data set and its truth in the formats stereo/depth training loaders read
# (docs/training-data.md). OpenCV (16-bit PNG) stays inside src/.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
evg_module(training
  SOURCES src/pair_rectify.cpp src/formats.cpp src/export_training.cpp
  PUBLIC evg::core evg::io
  PRIVATE ${OpenCV_LIBS})
target_include_directories(evg_training SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
