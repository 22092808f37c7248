obscura_add_library(volume
  SOURCES
    min_max_pyramid.cc
    projected_view.cc
    voxel_pixel_kernel.cc
    probabilistic_hull.cc
    label_grid.cc
    dynamic_vdb.cc
    mesh_export.cc
    options_fields.cc
  DEPS
    PUBLIC obscura_core OpenVDB::openvdb TBB::tbb opencv_core)

# The nearest-pixel kernel must match ProjectedView::EvidenceAt bit for bit: no FMA contraction;
# its selects blend both sides, which the compiler may only do without trapping semantics.
set_source_files_properties(voxel_pixel_kernel.cc PROPERTIES COMPILE_OPTIONS "-fno-trapping-math;-ffp-contract=off")
