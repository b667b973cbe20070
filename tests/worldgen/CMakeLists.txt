evg_tests_per_file(worldgen LIBS evg::worldgen evg::sim evg::physics
  FILES floor_plan_test.cpp generated_world_test.cpp)
# The floor-plan test holds the raster and its covers to known answers: it sees the internals.
evg_sees_internals(worldgen_floor_plan_test worldgen)
target_compile_definitions(worldgen_generated_world_test PRIVATE
  EVG_SCENE_ASSETS="${PROJECT_SOURCE_DIR}/scenes/assets")
