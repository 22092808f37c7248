obscura_add_test(report/reprojection_test SOURCES reprojection_test.cc DEPS obscura_report)
# Report tests (report_*_test.cc, one per plot kind) are globbed.
file(GLOB OBSCURA_REPORT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/report_*_test.cc)
foreach(src ${OBSCURA_REPORT_TESTS})
  get_filename_component(name ${src} NAME_WE)
  obscura_add_test(report/${name} SOURCES ${name}.cc DEPS obscura_report)
endforeach()
