# Module layering, checked by the sources' includes (docs/architecture.md).
obscura_add_test(architecture/module_layers SOURCES module_layers_test.cc module_layers.cc DEPS)
