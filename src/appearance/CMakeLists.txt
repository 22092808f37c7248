obscura_add_library(appearance
  SOURCES
    silhouette_sensor.cc
    view_miss_estimation.cc
    background_model.cc
    background_variance_prior.cc
    color_compensation.cc
    shadow_model.cc
    shadow_texture.cc
    color_gmm.cc
    model_file.cc
    pixel_footprint.cc
    pixel_likelihoods.cc
    foreground_evidence.cc
    evidence_kernels.cc
    likelihood_kernels.cc
    upper_median.cc
    appearance_store.cc
    options_fields.cc
  DEPS
    PUBLIC obscura_core opencv_core opencv_imgproc opencv_ml
    PRIVATE opencv_imgcodecs spdlog::spdlog)

# The row kernels blend both sides of float selects (-inf / NaN inputs): only without trapping
# semantics may the compiler do that, and so vectorize them (evidence_kernels.cc). Values do not
# depend on the flag.
set_source_files_properties(evidence_kernels.cc PROPERTIES COMPILE_OPTIONS "-fno-trapping-math")
