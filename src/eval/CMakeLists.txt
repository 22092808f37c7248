# SPDX-License-Identifier: Apache-2.0
obscura_add_library(eval
  SOURCES
    calibration_score.cc
    discovery_score.cc
    evaluate.cc
    frame_counts.cc
    label_matching.cc
    lattice.cc
    occluded_recall.cc
    occluder_concavity.cc
    occluder_score.cc
    options_fields.cc
    object_depth_raster.cc
    revealed_occluder.cc
    tracks_csv.cc
    truth_positions.cc
  DEPS
    PUBLIC obscura_core obscura_volume OpenVDB::openvdb nlohmann_json::nlohmann_json
    PRIVATE TBB::tbb)
