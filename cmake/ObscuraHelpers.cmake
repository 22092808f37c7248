# obscura_add_library(<module> SOURCES ... DEPS ...): target obscura_<module>, alias Obscura::<module>.
function(obscura_add_library module)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  set(target obscura_${module})
  add_library(${target} ${ARG_SOURCES})
  add_library(Obscura::${module} ALIAS ${target})
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${module} POSITION_INDEPENDENT_CODE ON)
  target_include_directories(${target} PUBLIC
    $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include> $<INSTALL_INTERFACE:include>
    PRIVATE ${PROJECT_SOURCE_DIR}/src)
  target_compile_features(${target} PUBLIC cxx_std_17)
  target_compile_options(${target} PRIVATE -Wall -Wextra)
  target_link_libraries(${target} ${ARG_DEPS})
  install(TARGETS ${target} EXPORT ObscuraTargets ARCHIVE DESTINATION lib LIBRARY DESTINATION lib)
endfunction()

# obscura_add_test(<module>/<name> SOURCES ... DEPS ...): a GoogleTest binary, tests discovered by ctest.
function(obscura_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  string(REPLACE "/" "_" target "test_${name}")
  add_executable(${target} ${ARG_SOURCES})
  target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE ${ARG_DEPS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    OBSCURA_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    OBSCURA_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
    OBSCURA_BINARY="$<TARGET_FILE:obscura>")
  # Only tests that run the CLI need the binary built first; the rest stay buildable on their own.
  foreach(src ${ARG_SOURCES})
    get_filename_component(abs ${src} ABSOLUTE)
    file(READ ${abs} content)
    string(REGEX MATCH "OBSCURA_BINARY|run_obscura\\.h" uses_cli "${content}")
    if(uses_cli OR name MATCHES "^cli/")
      add_dependencies(${target} obscura)
      break()
    endif()
  endforeach()
  include(GoogleTest)
  gtest_discover_tests(${target} TEST_PREFIX "${name}." DISCOVERY_TIMEOUT 60
    PROPERTIES ENVIRONMENT "OMP_NUM_THREADS=1")
endfunction()
