# The browser app of `umbra serve` (tools/web, issue 30): Vite bundles src/ with three and uPlot
# into <build>/share/umbra/web, where the build's umbra finds it (tools/serve/src/static_app.cpp:
# share/umbra/web beside the program's folder), and `cmake --install` puts it at the same place
# under the prefix. Built when node, npm and the pinned packages (`npm ci` here: tools/setup.sh
# runs it) are there; otherwise the service runs without its app and says so at /app/.
include(GNUInstallDirs)
# The sanitizer presets turn it off: the bundle is the same JavaScript in every tree, and the
# tests that open it (web_app) run in the Release suite only.
option(UMBRA_BUILD_WEB "Build the browser app (needs Node.js 20.19 or later and npm ci in tools/web)" ON)
if(NOT UMBRA_BUILD_WEB)
  message(STATUS "Browser app: off (UMBRA_BUILD_WEB=OFF)")
  return()
endif()
find_program(UMBRA_NODE node)
set(umbra_web_out "${PROJECT_BINARY_DIR}/share/umbra/web")
if(UMBRA_NODE)
  execute_process(COMMAND ${UMBRA_NODE} --version OUTPUT_VARIABLE umbra_node_version OUTPUT_STRIP_TRAILING_WHITESPACE
                  ERROR_QUIET)
  string(REGEX REPLACE "^v" "" umbra_node_version "${umbra_node_version}")
endif()
# Vite 8 runs on Node.js 20.19 or later (Debian 12's own nodejs is 18).
if(NOT UMBRA_NODE OR umbra_node_version VERSION_LESS 20.19)
  message(STATUS "Browser app: off (needs Node.js 20.19 or later; found '${umbra_node_version}')")
  return()
endif()
if(NOT EXISTS "${CMAKE_CURRENT_SOURCE_DIR}/node_modules/vite/bin/vite.js")
  message(STATUS "Browser app: off (run `npm ci` in tools/web; tools/setup.sh does)")
  return()
endif()
message(STATUS "Browser app: on (${umbra_web_out})")
file(GLOB_RECURSE umbra_web_sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/src/*")
# The examples are bundled into the app (src/scenario_files.js).
file(GLOB umbra_web_examples CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/examples/*.json" "${PROJECT_SOURCE_DIR}/examples/data/*")
add_custom_command(OUTPUT "${umbra_web_out}/index.html"
  COMMAND ${CMAKE_COMMAND} -E env "UMBRA_WEB_OUT=${umbra_web_out}"
          ${UMBRA_NODE} node_modules/vite/bin/vite.js build --logLevel warn
  WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}"
  DEPENDS ${umbra_web_sources} ${umbra_web_examples} index.html vite.config.js package.json package-lock.json
  COMMENT "the browser app (Vite) into share/umbra/web"
  VERBATIM)
add_custom_target(umbra_web ALL DEPENDS "${umbra_web_out}/index.html")
install(DIRECTORY "${umbra_web_out}/" DESTINATION "${CMAKE_INSTALL_DATADIR}/umbra/web")
