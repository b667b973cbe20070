# The page of `evgrid view`: three.js bundled by esbuild, both from npm at the versions of
# package-lock.json (npm ci), into build/<config>/viewer-web/dist. Without node and npm the page
# is not built; `evgrid view` then says so and the browser test skips.
find_program(EVG_NODE node)
find_program(EVG_NPM npm)
set(EVG_VIEWER_WEB_DIR ${PROJECT_BINARY_DIR}/viewer-web/dist CACHE INTERNAL
    "the bundled page of evgrid view")
if(NOT EVG_NODE OR NOT EVG_NPM)
  message(STATUS "evgrid view: node or npm not found, the viewer page is not built "
                 "(scripts/install-deps installs them)")
  return()
endif()
set(work ${PROJECT_BINARY_DIR}/viewer-web)
file(MAKE_DIRECTORY ${work})
set(installed ${work}/npm-ci.stamp)
add_custom_command(OUTPUT ${installed}
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
          ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${work}/
  COMMAND ${EVG_NPM} ci --no-audit --no-fund --loglevel=error
  COMMAND ${CMAKE_COMMAND} -E touch ${installed}
  WORKING_DIRECTORY ${work}
  DEPENDS package.json package-lock.json
  COMMENT "npm ci: three.js and esbuild for the viewer page"
  VERBATIM)
set(page_sources index.html viewer.css build.mjs src/main.js src/cells.js src/controls.js
    src/frame_budget.js
    src/stops.js src/ui.js)
set(page ${EVG_VIEWER_WEB_DIR}/index.html ${EVG_VIEWER_WEB_DIR}/viewer.js
    ${EVG_VIEWER_WEB_DIR}/viewer.css)
add_custom_command(OUTPUT ${page}
  COMMAND ${EVG_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/build.mjs --node-modules ${work}/node_modules
          --out ${EVG_VIEWER_WEB_DIR}
  DEPENDS ${installed} ${page_sources}
  COMMENT "esbuild: the viewer page"
  VERBATIM)
add_custom_target(viewer_web ALL DEPENDS ${page})
