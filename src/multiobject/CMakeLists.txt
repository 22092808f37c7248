obscura_add_library(multiobject
  SOURCES
    sparse_labels.cc
    mixed_pixel_terms.cc
    coarse_inference.cc
    dominant_voxels.cc
    refined_inference.cc
    soft_prior.cc
    localization.cc
    object_discovery.cc
    appearance_learning.cc
    tracks_csv.cc
    block_inference.cc
    multi_object_tracker.cc
    label_vdb.cc
    tracker_state.cc
    analytic_scene.cc
    options_fields.cc
  DEPS
    PUBLIC obscura_core obscura_appearance obscura_volume OpenVDB::openvdb TBB::tbb opencv_core
    PRIVATE spdlog::spdlog)
