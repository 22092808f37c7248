# Occluder module tests (issue 5). The analytic pillar scene is shared by the scene and map tests.
add_library(occluder_test_scene STATIC pillar_scene.cc)
target_include_directories(occluder_test_scene PUBLIC ${PROJECT_SOURCE_DIR}/tests)
target_link_libraries(occluder_test_scene PUBLIC obscura_core obscura_appearance obscura_occluder)

obscura_add_test(occluder/occluder_model_test SOURCES occluder_model_test.cc DEPS obscura_occluder)
obscura_add_test(occluder/viewing_line_modes_test SOURCES viewing_line_modes_test.cc
  DEPS obscura_occluder occluder_test_scene)
obscura_add_test(occluder/occluder_scene_test SOURCES occluder_scene_test.cc
  DEPS obscura_occluder occluder_test_scene)
obscura_add_test(occluder/occluder_map_test SOURCES occluder_map_test.cc
  DEPS obscura_occluder occluder_test_scene ${OCTOMAP_LIBRARIES})
obscura_add_test(occluder/occluder_cli_test SOURCES occluder_cli_test.cc
  DEPS obscura_occluder occluder_test_scene nlohmann_json::nlohmann_json)
obscura_add_test(occluder/view_occlusion_test SOURCES view_occlusion_test.cc
  DEPS obscura_occluder occluder_test_scene)
obscura_add_test(occluder/occluder_culling_test SOURCES occluder_culling_test.cc
  DEPS obscura_occluder occluder_test_scene)
obscura_add_test(occluder/occluder_map_kill_test SOURCES occluder_map_kill_test.cc DEPS obscura_occluder)
