obscura_add_library(appearance
  SOURCES
    silhouette_sensor.cc
  DEPS
    PUBLIC obscura_core opencv_core opencv_imgproc opencv_ml)
