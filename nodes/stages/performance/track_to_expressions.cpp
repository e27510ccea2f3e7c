#include "nodes/stages/performance/track_to_expressions.h"

#include <algorithm>

namespace furrow {

Eigen::MatrixXd track_to_expressions(const WeightTrack& track, const std::vector<std::string>& expression_names,
                                     std::vector<std::string>& unused) {
  Eigen::MatrixXd out = Eigen::MatrixXd::Zero(track.weights.rows(), Eigen::Index(expression_names.size()));
  auto index_of = [&](const std::string& name) {
    const auto at = std::find(expression_names.begin(), expression_names.end(), name);
    return at == expression_names.end() ? Eigen::Index(-1) : Eigen::Index(at - expression_names.begin());
  };
  for (size_t k = 0; k < track.names.size(); ++k) {
    std::vector<Eigen::Index> targets;
    if (const Eigen::Index e = index_of(track.names[k]); e >= 0) targets.push_back(e);
    else
      for (const char* side : {"_L", "_R"})
        if (const Eigen::Index e = index_of(track.names[k] + side); e >= 0) targets.push_back(e);
    // The other way: a track split by side (keyframes' browInnerUp_L and _R)
    // drives a face's one browInnerUp with the mean of the two.
    const std::string& n = track.names[k];
    if (targets.empty() && n.size() > 2 && (n.compare(n.size() - 2, 2, "_L") == 0 || n.compare(n.size() - 2, 2, "_R") == 0))
      if (const Eigen::Index e = index_of(n.substr(0, n.size() - 2)); e >= 0) {
        out.col(e) += 0.5 * track.weights.col(Eigen::Index(k));
        continue;
      }
    if (targets.empty()) {
      if (track.weights.rows() > 0 && track.weights.col(Eigen::Index(k)).maxCoeff() > 0) unused.push_back(track.names[k]);
      continue;
    }
    for (Eigen::Index e : targets) out.col(e) = track.weights.col(Eigen::Index(k));
  }
  return out;
}

}  // namespace furrow
