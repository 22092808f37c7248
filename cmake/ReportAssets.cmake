# The report's 3D view (docs/report.md): three.js from npm (tools/report3d/, installed by
# tools/setup.sh), bundled with esbuild into <build>/report_assets/three_bundle.js, a classic script,
# next to the viewer tools/report3d/scene3d_view.js; WriteReport copies both into every report/ (so nothing is fetched when a report is viewed). The
# `obscura` binary finds the folder next to itself (<exe>/../report_assets) or through the
# environment variable OBSCURA_REPORT_ASSETS. Without node_modules the reports have no 3D view
# and say so.
set(OBSCURA_REPORT3D_DIR ${PROJECT_SOURCE_DIR}/tools/report3d)
set(OBSCURA_REPORT_ASSETS_DIR ${PROJECT_BINARY_DIR}/report_assets)
set(_esbuild ${OBSCURA_REPORT3D_DIR}/node_modules/.bin/esbuild)
if(EXISTS ${_esbuild} AND EXISTS ${OBSCURA_REPORT3D_DIR}/node_modules/three/package.json)
  add_custom_command(
    OUTPUT ${OBSCURA_REPORT_ASSETS_DIR}/three_bundle.js
    COMMAND ${CMAKE_COMMAND} -E make_directory ${OBSCURA_REPORT_ASSETS_DIR}
    COMMAND ${_esbuild} ${OBSCURA_REPORT3D_DIR}/three_entry.js --bundle --minify --format=iife
            --log-level=warning --outfile=${OBSCURA_REPORT_ASSETS_DIR}/three_bundle.js
    COMMAND ${CMAKE_COMMAND} -E copy ${OBSCURA_REPORT3D_DIR}/scene3d_view.js ${OBSCURA_REPORT_ASSETS_DIR}/scene3d_view.js
    DEPENDS ${OBSCURA_REPORT3D_DIR}/three_entry.js ${OBSCURA_REPORT3D_DIR}/scene3d_view.js
            ${OBSCURA_REPORT3D_DIR}/node_modules/three/package.json
    COMMENT "Bundling three.js for the report's 3D view"
    VERBATIM)
  add_custom_target(report_assets ALL DEPENDS ${OBSCURA_REPORT_ASSETS_DIR}/three_bundle.js)
  add_dependencies(obscura report_assets)
  message(STATUS "Report 3D view: three.js bundled from ${OBSCURA_REPORT3D_DIR}/node_modules")
else()
  message(STATUS "Report 3D view: off (no ${OBSCURA_REPORT3D_DIR}/node_modules; run tools/setup.sh)")
endif()
# Installed binaries look in <prefix>/share/obscura/report_assets (ReportAssetsDir, plot_scene3d.h).
if(TARGET report_assets)
  install(FILES ${OBSCURA_REPORT_ASSETS_DIR}/three_bundle.js ${OBSCURA_REPORT_ASSETS_DIR}/scene3d_view.js
          DESTINATION share/obscura/report_assets)
endif()
