# The browser dashboard: static files from web/www plus three.js and uPlot vendored from npm at
# build time (npm ci against package-lock.json), all assembled in ${PROJECT_BINARY_DIR}/web/www,
# which tunnelfly-ground serves by default. No CDN at run time.
find_program(TUNNELFLY_NPM npm)

set(web_out ${PROJECT_BINARY_DIR}/web/www)
set(npm_dir ${CMAKE_CURRENT_BINARY_DIR}/npm)
set(web_files index.html style.css app.js scene.js plots.js map_frame.js)

set(copied "")
foreach(f IN LISTS web_files)
  add_custom_command(OUTPUT ${web_out}/${f}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/www/${f} ${web_out}/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/www/${f})
  list(APPEND copied ${web_out}/${f})
endforeach()

if(TUNNELFLY_NPM)
  set(three ${npm_dir}/node_modules/three)
  set(vendor ${web_out}/vendor)
  file(MAKE_DIRECTORY ${npm_dir})  # WORKING_DIRECTORY must exist before the command runs
  add_custom_command(OUTPUT ${npm_dir}/node_modules/.package-lock.json
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/package.json
            ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json ${npm_dir}
    COMMAND ${TUNNELFLY_NPM} ci --no-audit --no-fund --prefer-offline --loglevel=error
    WORKING_DIRECTORY ${npm_dir}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json
    COMMENT "npm ci: three.js and uPlot for the dashboard")
  # three's build (module + core), the addons the dashboard imports, and uPlot.
  add_custom_command(OUTPUT ${vendor}/.stamp
    COMMAND ${CMAKE_COMMAND} -E make_directory ${vendor}/three/build ${vendor}/uplot
            ${vendor}/three/examples/jsm/controls ${vendor}/three/examples/jsm/lines
    COMMAND ${CMAKE_COMMAND} -E copy ${three}/build/three.module.js ${three}/build/three.core.js
            ${vendor}/three/build
    COMMAND ${CMAKE_COMMAND} -E copy ${three}/examples/jsm/controls/OrbitControls.js
            ${vendor}/three/examples/jsm/controls
    COMMAND ${CMAKE_COMMAND} -E copy ${three}/examples/jsm/lines/Line2.js
            ${three}/examples/jsm/lines/LineGeometry.js ${three}/examples/jsm/lines/LineMaterial.js
            ${three}/examples/jsm/lines/LineSegments2.js
            ${three}/examples/jsm/lines/LineSegmentsGeometry.js
            ${vendor}/three/examples/jsm/lines
    COMMAND ${CMAKE_COMMAND} -E copy ${npm_dir}/node_modules/uplot/dist/uPlot.esm.js
            ${npm_dir}/node_modules/uplot/dist/uPlot.min.css ${vendor}/uplot
    COMMAND ${CMAKE_COMMAND} -E touch ${vendor}/.stamp
    DEPENDS ${npm_dir}/node_modules/.package-lock.json)
  list(APPEND copied ${vendor}/.stamp)
else()
  message(WARNING "web: npm not found; the dashboard is copied without three.js/uPlot and will "
                  "not render (install nodejs/npm: deploy/install-deps.sh)")
endif()

add_custom_target(tunnelfly_web ALL DEPENDS ${copied})
if(TARGET tunnelfly-ground)
  add_dependencies(tunnelfly-ground tunnelfly_web)
endif()
