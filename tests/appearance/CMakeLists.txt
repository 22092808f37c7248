foreach(name background_model color_compensation shadow_model color_gmm silhouette_sensor foreground_evidence appearance_store view_miss_estimation evidence_kernels likelihood_kernels upper_median pixel_footprint mask_sensor_estimation)
  obscura_add_test(appearance/${name}_test SOURCES ${name}_test.cc DEPS obscura_appearance opencv_imgcodecs)
endforeach()
