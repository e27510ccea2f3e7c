#pragma once
// Node-adapter helper: marker correspondences from two index lists (the
// node's params, named in messages), each falling back to a connected face
// model's landmarks (same convention
// on both sides, e.g. iBUG 68). A pair with -1 on either side (a landmark
// one face lacks) is left out. Throws naming the node when the two sides
// differ in count or fewer than 4 pairs remain, or when an entry is not an
// index.
#include <fmt/format.h>

#include <cmath>
#include <utility>
#include <vector>

#include "graph/api/node.h"
#include "nodes/values/face_model_value.h"

namespace furrow {

// One side: the param's name and its vertex indices, and the face model input.
struct MarkerSide {
  const char* param;
  const std::vector<double>& indices;
  OptionalIn<FaceModelValue> model;
};

inline std::vector<std::pair<int, int>> marker_pairs(const ComputeContext& ctx, const MarkerSide& first, const MarkerSide& second) {
  auto side = [&](const MarkerSide& s) {
    std::vector<int> out;
    for (double v : s.indices) {
      if (v != std::floor(v) || v < -1) throw std::runtime_error(fmt::format("param {} holds {}, not a vertex index", s.param, v));
      out.push_back(int(v));
    }
    if (out.empty() && ctx.has(s.model)) out = ctx.in(s.model)->model.landmarks;
    return out;
  };
  const std::vector<int> a = side(first), b = side(second);
  if (a.size() != b.size() || a.empty())
    throw std::runtime_error(fmt::format("{} {} and {} {} (connect {} and {}, or set both lists)", a.size(), first.param, b.size(),
                                         second.param, first.model.name, second.model.name));
  std::vector<std::pair<int, int>> pairs;
  for (size_t k = 0; k < a.size(); ++k)
    if (a[k] >= 0 && b[k] >= 0) pairs.push_back({a[k], b[k]});
  if (pairs.size() < 4)
    throw std::runtime_error(fmt::format("only {} marker pairs where both faces have the point (at least 4 needed)", pairs.size()));
  return pairs;
}

}  // namespace furrow
