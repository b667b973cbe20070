# evg::viewer: the cells, the run's files and the export; then `evgrid view` in a real browser.
evg_tests_per_file(viewer LIBS evg::viewer evg::metrics nlohmann_json::nlohmann_json
  FILES cells_test.cpp export_test.cpp view_cli_test.cpp)
target_compile_definitions(viewer_view_cli_test PRIVATE EVG_EVGRID="$<TARGET_FILE:evgrid>")
add_dependencies(viewer_view_cli_test evgrid)

# The page in Debian's chromium, headless, driven over the DevTools protocol: it makes the quick
# hallway run, serves it with `evgrid view --port 0`, and checks what the page draws. Without
# node, chromium or the built page it says which is missing and is skipped (exit 77).
add_test(NAME Viewer.BrowserShowsTheQuickRun
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh $<TARGET_FILE:evgrid>
                 ${EVG_VIEWER_WEB_DIR} ${PROJECT_BINARY_DIR}/viewer-browser-test)
set_tests_properties(Viewer.BrowserShowsTheQuickRun PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
