# evg::training: the data set and its truth in the formats stereo/depth training loaders read
# (docs/training-data.md). 16-bit PNG comes from evg::io; the tests read every file back with
# OpenCV.
evg_module(training
  SOURCES src/pair_rectify.cpp src/formats.cpp src/export_training.cpp
  PUBLIC evg::core evg::io)
