// A library named like a plugin that exports no entry point: must be refused by name.
extern "C" __attribute__((visibility("default"))) int not_a_gilab_plugin(void) { return 0; }
