# SPDX-License-Identifier: Apache-2.0
# Camera refinement from silhouette consistency (Ceres); above appearance, below pipeline.
obscura_add_library(calibration
  SOURCES
    calibrate_scene.cc
    camera_parameters.cc
    contour_samples.cc
    frontier.cc
    refine_calibration.cc
    silhouette_field.cc
    silhouette_source.cc
  DEPS
    PUBLIC obscura_core obscura_appearance Ceres::ceres opencv_core nlohmann_json::nlohmann_json
    PRIVATE TBB::tbb spdlog::spdlog opencv_imgproc opencv_imgcodecs)
