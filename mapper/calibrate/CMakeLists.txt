# evg::calibrate: self-calibration of the rig from the run's own images (docs/calibration.md).
evg_module(calibrate
  SOURCES src/self_calibration.cpp src/self_calibration_match.cpp src/self_calibration_solve.cpp
          src/rig_check.cpp
          src/pick_views.cpp src/colour_samples.cpp src/colour_fit.cpp
  PUBLIC evg::core evg::io evg::stereo)
