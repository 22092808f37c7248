obscura_add_test(volume/volume
  SOURCES
    min_max_pyramid_test.cc
    projected_view_test.cc
    probabilistic_hull_test.cc
    occluded_hull_test.cc
    label_grid_test.cc
    dynamic_vdb_test.cc
    mesh_export_test.cc
  DEPS
    obscura_volume obscura_appearance)
