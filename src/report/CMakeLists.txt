# report/ of a run (docs/report.md): contact sheet, reprojection IoU, plots, index.html. Below the
# pipeline: it reads records (occluder/occluder_volume_sample.h, multiobject/tracks_csv.h, ...),
# never a pipeline header. Plots (plot_*.cc, one plot kind per file) are globbed.
file(GLOB OBSCURA_REPORT_PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot_*.cc)
obscura_add_library(report
  SOURCES
    contact_sheet.cc
    report.cc
    reprojection.cc
    ${OBSCURA_REPORT_PLOT_SOURCES}
  DEPS
    PUBLIC obscura_core obscura_occluder obscura_multiobject OpenVDB::openvdb TBB::tbb opencv_core
    PRIVATE spdlog::spdlog opencv_imgproc opencv_imgcodecs)
