# config/*.yaml against the options structs' defaults, key by key (core/options_tree.h).
obscura_add_test(config/config_defaults SOURCES config_defaults_test.cc DEPS obscura_pipeline obscura_eval)
