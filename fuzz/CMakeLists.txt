# libFuzzer targets (OBSCURA_FUZZ=ON, clang; docs/robustness.md). Each links the libraries of the
# loader it fuzzes, built with -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists).
# Seed corpora: tests/data/bad/ and fuzz/seeds/ (tools/fuzz.sh).
function(obscura_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(fuzz_${name} ${name}_fuzzer.cc ${ARG_SOURCES})
  target_include_directories(fuzz_${name} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(fuzz_${name} PRIVATE ${ARG_DEPS})
  target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer,address,undefined)
  add_dependencies(fuzz_all fuzz_${name})
endfunction()

add_custom_target(fuzz_all)
obscura_add_fuzzer(scene DEPS obscura_core)
obscura_add_fuzzer(calibration DEPS obscura_core)
obscura_add_fuzzer(occluder_map DEPS obscura_occluder)
obscura_add_fuzzer(vdb DEPS obscura_eval obscura_volume)
# The checkpoint file code alone (checkpoint_file.cc needs core only; the pipeline library would
# pull in every module).
obscura_add_fuzzer(checkpoint SOURCES ${PROJECT_SOURCE_DIR}/src/pipeline/checkpoint_file.cc
  DEPS obscura_core nlohmann_json::nlohmann_json OpenVDB::openvdb)
