obscura_add_library(occluder
  SOURCES
    foreground_share.cc
    occluder_export.cc
    occluder_integrator.cc
    occluder_map.cc
    occluder_model.cc
    occluder_octree.cc
    occlusion_prior.cc
    options_fields.cc
    reliability_diagnosis.cc
    view_depth_buffer.cc
    viewing_line_modes.cc
  DEPS
    PUBLIC obscura_core obscura_volume OpenVDB::openvdb TBB::tbb opencv_core nlohmann_json::nlohmann_json
    PRIVATE ${OCTOMAP_LIBRARIES})
target_include_directories(obscura_occluder PRIVATE ${OCTOMAP_INCLUDE_DIRS})
