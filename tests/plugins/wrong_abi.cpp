// A plugin marked and built for another engine ABI: the loader must refuse it
// from its mark, before its constructor (which leaves a file where
// $FURROW_TEST_CONSTRUCTOR_RAN says) can run.
#include <cstdio>
#include <cstdlib>

#include "graph/api/registry.h"
extern "C" __attribute__((section(".furrow_plugin"), used, visibility("default"))) const char furrow_plugin_marker[] =
    "furrow-plugin abi=999";
extern "C" __attribute__((visibility("default"))) int furrow_plugin_abi() { return 999; }
extern "C" __attribute__((visibility("default"))) const char* furrow_plugin_name() { return "wrong_abi"; }
extern "C" __attribute__((visibility("default"))) void furrow_plugin_register(furrow::Registry*) {}

__attribute__((constructor)) static void announce() {
  if (const char* f = std::getenv("FURROW_TEST_CONSTRUCTOR_RAN"))
    if (FILE* out = std::fopen(f, "w")) std::fclose(out);
}
