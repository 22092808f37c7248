# The multiobject tests never run the CLI, so they are plain GoogleTest binaries without the
# dependency on the `obscura` executable that obscura_add_test adds (building them then does not
# rebuild every module of the project).
function(obscura_multiobject_test name)
  set(target test_multiobject_${name})
  add_executable(${target} ${name}_test.cc)
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE obscura_multiobject GTest::gtest GTest::gtest_main)
  include(GoogleTest)
  gtest_discover_tests(${target} TEST_PREFIX "multiobject/${name}." DISCOVERY_TIMEOUT 60)
endfunction()

foreach(name mixed_pixel_terms refined_inference localization object_discovery tracks_csv block_inference
             multi_object_tracker)
  obscura_multiobject_test(${name})
endforeach()
