# The training export runs the built evgrid (EVG_EVGRID) and renders the truth again with sim.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc calib3d)
find_package(yaml-cpp REQUIRED)
evg_tests_per_file(mapper_training LIBS evg::training evg::sim evg::io ${OpenCV_LIBS} yaml-cpp
  FILES export_training_test.cpp)
foreach(test ${EVG_TESTS_ADDED})
  target_include_directories(${test} SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(${test} PRIVATE EVG_EVGRID="$<TARGET_FILE:evgrid>")
  add_dependencies(${test} evgrid)
endforeach()
