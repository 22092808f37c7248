# SPDX-License-Identifier: Apache-2.0
obscura_add_library(synth
  SOURCES
    camera_rig.cc
    generator.cc
    gt_masks.cc
    ground_truth_vdb.cc
    image_formation.cc
    mesh_ply.cc
    perturb_calibration.cc
    presets.cc
    primitive.cc
    randomize.cc
    renderer.cc
    synth_spec.cc
    walker.cc
  DEPS
    PUBLIC obscura_core Eigen3::Eigen opencv_core TBB::tbb
    PRIVATE OpenVDB::openvdb opencv_imgproc opencv_imgcodecs yaml-cpp nlohmann_json::nlohmann_json spdlog::spdlog)
