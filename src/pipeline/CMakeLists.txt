# The reconstruction driver: frame loop, outputs, report, bench (docs/reconstruct.md).
obscura_add_library(pipeline
  SOURCES
    bench.cc
    contact_sheet.cc
    frame_selection.cc
    reconstruct.cc
    report.cc
    reprojection.cc
    view_evidence.cc
  DEPS
    PUBLIC obscura_core obscura_appearance obscura_volume OpenVDB::openvdb TBB::tbb nlohmann_json::nlohmann_json
    PRIVATE spdlog::spdlog opencv_imgproc opencv_imgcodecs)
