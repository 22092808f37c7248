# CLI tests: run the `obscura` binary (OBSCURA_BINARY) and check exit codes and messages.
obscura_add_test(cli/bad_input SOURCES bad_input_test.cc DEPS Obscura::core)
obscura_add_test(cli/info SOURCES info_test.cc DEPS Obscura::core yaml-cpp nlohmann_json::nlohmann_json)
# docs/cli.md lists exactly the flags every subcommand's --help prints (tests/cli/cli_docs_test.py).
find_program(OBSCURA_PYTHON3_CLI python3 PATHS /usr/bin NO_DEFAULT_PATH)
add_test(NAME cli_docs COMMAND ${OBSCURA_PYTHON3_CLI} ${CMAKE_CURRENT_SOURCE_DIR}/cli_docs_test.py $<TARGET_FILE:obscura>
         ${PROJECT_SOURCE_DIR}/docs/cli.md)
# --json on every command that reports something prints one JSON document (tests/cli/cli_json_test.py).
add_test(NAME cli_json COMMAND ${OBSCURA_PYTHON3_CLI} ${CMAKE_CURRENT_SOURCE_DIR}/cli_json_test.py $<TARGET_FILE:obscura>
         ${CMAKE_BINARY_DIR}/cli-json-test)
obscura_add_test(cli/bad_corpus SOURCES bad_corpus_test.cc DEPS Obscura::core)
obscura_add_test(cli/bad_state SOURCES bad_state_test.cc DEPS Obscura::core Obscura::occluder)
obscura_add_test(cli/fault SOURCES fault_test.cc DEPS Obscura::core)
