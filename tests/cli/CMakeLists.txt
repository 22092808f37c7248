# CLI tests: run the `obscura` binary (OBSCURA_BINARY) and check exit codes and messages.
obscura_add_test(cli/bad_input SOURCES bad_input_test.cc DEPS Obscura::core)
obscura_add_test(cli/info SOURCES info_test.cc DEPS Obscura::core yaml-cpp nlohmann_json::nlohmann_json)
obscura_add_test(cli/bad_corpus SOURCES bad_corpus_test.cc DEPS Obscura::core)
obscura_add_test(cli/bad_state SOURCES bad_state_test.cc DEPS Obscura::core Obscura::occluder)
obscura_add_test(cli/fault SOURCES fault_test.cc DEPS Obscura::core)
