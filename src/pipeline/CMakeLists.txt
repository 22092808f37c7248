# The reconstruction driver: frame loop, outputs, report, bench (docs/reconstruct.md).
# Report plots (plot_*.cc, one plot kind per file) are globbed.
file(GLOB OBSCURA_PIPELINE_PLOT_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/plot_*.cc)
obscura_add_library(pipeline
  SOURCES
    bench.cc
    checkpoint.cc
    checkpoint_file.cc
    contact_sheet.cc
    frame_selection.cc
    gt_masks.cc
    multi_object_stage.cc
    occluder_stage.cc
    occluder_voxel_prior.cc
    reconstruct.cc
    reconstruct_options.cc
    report.cc
    reprojection.cc
    resource_budget.cc
    unoccluded_views.cc
    view_evidence.cc
    ${OBSCURA_PIPELINE_PLOT_SOURCES}
  DEPS
    PUBLIC obscura_core obscura_appearance obscura_volume obscura_occluder obscura_multiobject OpenVDB::openvdb TBB::tbb nlohmann_json::nlohmann_json
    PRIVATE spdlog::spdlog opencv_imgproc opencv_imgcodecs)
