# The one `evgrid` command line: one cmd_*.cpp per subcommand, each registering itself.
add_executable(evgrid
  evgrid/main.cpp evgrid/command.cpp evgrid/terminal.cpp evgrid/output_guard.cpp
  evgrid/cmd_simulate.cpp evgrid/cmd_calibrate.cpp evgrid/cmd_stereo.cpp evgrid/cmd_map.cpp
  evgrid/cmd_score.cpp evgrid/cmd_render.cpp evgrid/cmd_learn.cpp evgrid/cmd_export.cpp
  evgrid/cmd_export_training.cpp evgrid/cmd_batch.cpp evgrid/cmd_register.cpp
  evgrid/cmd_stress_registration.cpp evgrid/cmd_generate.cpp evgrid/cmd_view.cpp
  evgrid/static_server.cpp evgrid/rubber_sheet_option.cpp evgrid/cmd_likelihood.cpp
  evgrid/plot_script.cpp)
target_link_libraries(evgrid PRIVATE evg::warnings evg::core evg::io evg::sim evg::stereo
                      evg::calibrate evg::evidence evg::map evg::colour evg::views evg::export
                      evg::learn evg::register evg::training evg::metrics evg::worldgen evg::batch
                      evg::viewer CLI11::CLI11
                      nlohmann_json::nlohmann_json)
set_target_properties(evgrid PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# stress-registration draws its plot with this script (python3 and matplotlib).
set_source_files_properties(evgrid/cmd_stress_registration.cpp PROPERTIES COMPILE_DEFINITIONS
  EVG_PLOT_REGISTRATION="${PROJECT_SOURCE_DIR}/scripts/plot-registration")
set_source_files_properties(evgrid/cmd_likelihood.cpp PROPERTIES COMPILE_DEFINITIONS
  EVG_PLOT_LIKELIHOOD="${PROJECT_SOURCE_DIR}/scripts/plot-likelihood")
# generate copies the clutter models from the repository's scene assets by default.
set_source_files_properties(evgrid/cmd_generate.cpp PROPERTIES COMPILE_DEFINITIONS
  EVG_SCENE_ASSETS="${PROJECT_SOURCE_DIR}/scenes/assets")
# view serves its page with cpp-httplib (Debian's libcpp-httplib-dev, through pkg-config so that
# its TLS and compression switches match the library's build) and finds the bundled page here.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
target_link_libraries(evgrid PRIVATE PkgConfig::HTTPLIB)
set_source_files_properties(evgrid/cmd_view.cpp PROPERTIES COMPILE_DEFINITIONS
  EVG_VIEWER_WEB_DIR="${EVG_VIEWER_WEB_DIR}")
if(TARGET viewer_web)
  add_dependencies(evgrid viewer_web)  # `EVG_TARGET=evgrid scripts/build` builds the page too
endif()
