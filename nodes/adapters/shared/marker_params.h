#pragma once
// Node-adapter helper: marker correspondences from two index-list params,
// each falling back to a connected face model's landmarks (same convention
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

inline std::vector<std::pair<int, int>> marker_pairs(const ComputeContext& ctx, const char* first_param,
                                                     const char* first_model, const char* second_param, const char* second_model) {
  auto side = [&](const char* param, const char* model) {
    std::vector<int> out;
    for (double v : ctx.params().get_floats(param)) {
      if (v != std::floor(v) || v < -1) throw std::runtime_error(fmt::format("param {} holds {}, not a vertex index", param, v));
      out.push_back(int(v));
    }
    if (out.empty() && ctx.has_input(model)) out = ctx.in<FaceModelValue>(model)->model.landmarks;
    return out;
  };
  const std::vector<int> a = side(first_param, first_model), b = side(second_param, second_model);
  if (a.size() != b.size() || a.empty())
    throw std::runtime_error(fmt::format("{} {} and {} {} (connect {} and {}, or set both lists)", a.size(), first_param,
                                         b.size(), second_param, first_model, second_model));
  std::vector<std::pair<int, int>> pairs;
  for (size_t k = 0; k < a.size(); ++k)
    if (a[k] >= 0 && b[k] >= 0) pairs.push_back({a[k], b[k]});
  if (pairs.size() < 4)
    throw std::runtime_error(fmt::format("only {} marker pairs where both faces have the point (at least 4 needed)", pairs.size()));
  return pairs;
}

}  // namespace furrow
