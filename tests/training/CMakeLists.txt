# The training export of a quick data set, held to a fresh render of the truth (sim) and read
# back with OpenCV and yaml-cpp.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc calib3d)
find_package(yaml-cpp REQUIRED)
evg_tests_per_file(training LIBS evg::training evg::sim evg::io ${OpenCV_LIBS} yaml-cpp
  FILES export_training_test.cpp)
foreach(test ${EVG_TESTS_ADDED})
  target_include_directories(${test} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
endforeach()
