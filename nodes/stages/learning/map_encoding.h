#pragma once
// How displacement maps enter the VAE (within tanh's range) and come back.
// Wrinkle maps are sparse: most texels carry a fraction of a micrometre of
// fine detail, a few per cent carry furrows tens of times deeper. Divided by
// their largest value (linear), the typical texel is ~0.01 and the network
// learns nothing in a CPU budget; divided by a few RMS, the furrows saturate
// tanh. "asinh" companding keeps both: u = asinh(v / knee) / asinh(range /
// knee), linear below the knee (default: the RMS) and logarithmic above it,
// with the largest training value at ±1. Plain C++ (no libtorch).
#include <string>

#include "nodes/stages/learning/map_set.h"
#include "nodes/stages/learning/map_source.h"

namespace furrow {

struct MapEncoding {
  std::string kind = "linear";  // "linear" | "asinh"
  double range = 1;             // displacement that maps to ±1
  double knee = 1;              // asinh only: where it turns from linear to logarithmic

  double encode(double displacement) const;
  double decode(double network_value) const;  // clamped to ±1: the training range
};

// range 0: the largest |value| over valid texels; knee 0: their RMS. Throws
// for an unknown kind. The source is read once, a map at a time.
MapEncoding fit_map_encoding(const MapSource& train, const std::string& kind, double range = 0, double knee = 0);
MapEncoding fit_map_encoding(const MapSet& train, const std::string& kind, double range = 0, double knee = 0);

}  // namespace furrow
