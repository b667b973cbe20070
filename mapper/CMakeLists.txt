# The mapper: one library per stage (docs/architecture.md). No stage links evg::sim or reads
# the truth; each links only the stages it may use, so a wrong include fails to build.
find_package(octomap REQUIRED)
find_package(NLopt REQUIRED)
foreach(stage stereo calibrate evidence map register colour views export learn testing)
  add_subdirectory(${stage})
endforeach()
if(EVG_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
