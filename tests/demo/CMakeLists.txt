# The demo as tests (issue 18): one run of the demo's commands (fixture `demo`, tests/demo/run_demo.sh),
# then its acceptance figures and the browser test of its report (docs/report.md):
#  - demo_occluder: reliable occluder precision >= 0.9, recall >= 0.5 on the pillar;
#  - report_browser: headless Chromium opens report/index.html from file://: no console error,
#    every image loads, the 3D view draws; screenshots in <build>/artifacts/report.png and
#    report_3d.png (CI artifacts). Skipped (exit 77) only when /usr/bin/chromium is absent.
set(OBSCURA_DEMO_TEST_DIR ${CMAKE_BINARY_DIR}/demo-test)
add_test(NAME demo_run COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_demo.sh $<TARGET_FILE:obscura> ${OBSCURA_DEMO_TEST_DIR})
set_tests_properties(demo_run PROPERTIES FIXTURES_SETUP demo TIMEOUT 600)
find_program(OBSCURA_PYTHON3 python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME demo_occluder COMMAND ${OBSCURA_PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/check_demo_occluder.py
         ${OBSCURA_DEMO_TEST_DIR}/eval.json)
set_tests_properties(demo_occluder PROPERTIES FIXTURES_REQUIRED demo)
find_program(OBSCURA_NODE node)
if(OBSCURA_NODE)
  add_test(NAME report_browser COMMAND ${OBSCURA_NODE} ${PROJECT_SOURCE_DIR}/tools/report3d/browser_test.mjs
           ${OBSCURA_DEMO_TEST_DIR}/result/report/index.html ${CMAKE_BINARY_DIR}/artifacts/report.png /usr/bin/chromium)
  set_tests_properties(report_browser PROPERTIES FIXTURES_REQUIRED demo SKIP_RETURN_CODE 77 TIMEOUT 300)
else()
  add_test(NAME report_browser COMMAND sh -c "echo 'FAIL: node not found (tools/setup.sh installs nodejs)'; exit 1")
endif()
