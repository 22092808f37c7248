obscura_add_library(appearance
  SOURCES
    silhouette_sensor.cc
    view_miss_estimation.cc
    background_model.cc
    color_compensation.cc
    shadow_model.cc
    color_gmm.cc
    model_file.cc
    pixel_likelihoods.cc
    foreground_evidence.cc
    appearance_store.cc
  DEPS
    PUBLIC obscura_core opencv_core opencv_imgproc opencv_ml
    PRIVATE opencv_imgcodecs spdlog::spdlog)
