// A plugin that claims another engine ABI: the loader must refuse it.
#include "graph/registry.h"
extern "C" __attribute__((visibility("default"))) int furrow_plugin_abi() { return 999; }
extern "C" __attribute__((visibility("default"))) const char* furrow_plugin_name() { return "wrong_abi"; }
extern "C" __attribute__((visibility("default"))) void furrow_plugin_register(furrow::Registry*) {}
