// The learning stages as a module of their own (lib/furrow/modules/
// learning.so): libtorch loads only when a graph or a cache entry names one
// of their types (nodes/builtin_module.cpp declares which).
#include <torch/version.h>

#include "graph/plugin.h"

FURROW_PLUGIN("learning", "VAE, WEN and wrinkle evaluation on libtorch (paper section 5)")
FURROW_LIBRARY_VERSION("libtorch", TORCH_VERSION);
