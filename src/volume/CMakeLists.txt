obscura_add_library(volume
  SOURCES
    min_max_pyramid.cc
    projected_view.cc
    probabilistic_hull.cc
    label_grid.cc
    dynamic_vdb.cc
    mesh_export.cc
  DEPS
    PUBLIC obscura_core OpenVDB::openvdb TBB::tbb opencv_core)
