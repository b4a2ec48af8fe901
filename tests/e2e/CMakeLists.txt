# Browser end-to-end test of the dashboard (label integration) flying the REAL tunnelfly-vehicle:
# headless Debian Chromium driven by playwright-core from npm, installed into the build tree by a
# ctest fixture (never a browser download). Skips (exit 77) only when /usr/bin/chromium is absent.
# The screenshot is left at ${PROJECT_BINARY_DIR}/tests/e2e/dashboard.png.
find_program(TUNNELFLY_NODE node)
find_program(TUNNELFLY_NPM npm)
if(NOT TUNNELFLY_NODE OR NOT TUNNELFLY_NPM)
  message(STATUS "e2e: node/npm not found, dashboard_e2e not registered")
  return()
endif()

set(e2e_npm ${CMAKE_CURRENT_BINARY_DIR}/npm)
file(MAKE_DIRECTORY ${e2e_npm})
add_test(NAME dashboard_e2e_npm_ci
  COMMAND ${CMAKE_COMMAND} -E chdir ${e2e_npm} sh -c
    "cp ${CMAKE_CURRENT_SOURCE_DIR}/package.json ${CMAKE_CURRENT_SOURCE_DIR}/package-lock.json . && ${TUNNELFLY_NPM} ci --no-audit --no-fund --prefer-offline --loglevel=error")
set_tests_properties(dashboard_e2e_npm_ci PROPERTIES FIXTURES_SETUP e2e_npm LABELS integration
  TIMEOUT 300)

add_test(NAME dashboard_e2e COMMAND ${TUNNELFLY_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/dashboard.e2e.mjs)
set_tests_properties(dashboard_e2e PROPERTIES
  LABELS integration TIMEOUT 420 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED e2e_npm
  ENVIRONMENT "TUNNELFLY_SOURCE_DIR=${PROJECT_SOURCE_DIR};TUNNELFLY_BINARY_DIR=${PROJECT_BINARY_DIR};E2E_NODE_MODULES=${e2e_npm}/node_modules")

# The sweep's experiment page (static SVG + HTML written by tunnelfly-sweep) in the same browser.
add_test(NAME sweep_plots_e2e COMMAND ${TUNNELFLY_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/sweep_plots.e2e.mjs)
set_tests_properties(sweep_plots_e2e PROPERTIES
  LABELS integration TIMEOUT 180 SKIP_RETURN_CODE 77 FIXTURES_REQUIRED e2e_npm
  ENVIRONMENT "TUNNELFLY_BINARY_DIR=${PROJECT_BINARY_DIR};E2E_NODE_MODULES=${e2e_npm}/node_modules")
