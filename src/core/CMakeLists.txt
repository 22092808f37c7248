obscura_add_library(core
  SOURCES
    atomic_file.cc
    camera.cc
    calibration_formats.cc
    calibration_opencv.cc
    coverage.cc
    frame_source.cc
    logging.cc
    options_tree.cc
    progress.cc
    scene.cc
    scene_info.cc
    test_kill_point.cc
    volume_spec.cc
  DEPS
    PUBLIC Eigen3::Eigen opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json spdlog::spdlog TBB::tbb
    PRIVATE yaml-cpp opencv_calib3d)
