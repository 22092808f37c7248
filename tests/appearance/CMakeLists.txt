foreach(name background_model background_variance_prior color_compensation shadow_model shadow_texture color_gmm silhouette_sensor foreground_evidence appearance_store view_miss_estimation evidence_kernels likelihood_kernels upper_median pixel_footprint)
  obscura_add_test(appearance/${name}_test SOURCES ${name}_test.cc DEPS obscura_appearance opencv_imgcodecs)
endforeach()
