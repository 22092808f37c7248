# Core module tests: camera model, calibration formats, lattice, coverage, frames, scene.yaml.
obscura_add_test(core/camera SOURCES camera_test.cc DEPS Obscura::core opencv_calib3d)
obscura_add_test(core/calibration_formats SOURCES calibration_formats_test.cc DEPS Obscura::core)
obscura_add_test(core/volume_spec SOURCES volume_spec_test.cc DEPS Obscura::core)
obscura_add_test(core/coverage SOURCES coverage_test.cc DEPS Obscura::core)
obscura_add_test(core/frame_source SOURCES frame_source_test.cc DEPS Obscura::core)
obscura_add_test(core/scene SOURCES scene_test.cc DEPS Obscura::core)
obscura_add_test(core/atomic_file SOURCES atomic_file_test.cc DEPS Obscura::core)
obscura_add_test(core/fuzz_regression SOURCES fuzz_regression_test.cc DEPS Obscura::core)
