#include "nodes/stages/performance/keyframe_track.h"

#include <fmt/format.h>

#include <algorithm>
#include <map>
#include <stdexcept>

#include "nodes/stages/face_model/expression_animation.h"

namespace furrow {

WeightTrack keyframe_track(const std::vector<std::string>& keyframes, int transition, int hold, double fps) {
  if (!(fps > 0)) throw std::invalid_argument("keyframe_track: fps must be positive");
  WeightTrack t;
  std::vector<std::map<std::string, double>> keys;
  for (size_t k = 0; k < keyframes.size(); ++k) {
    std::map<std::string, double>& key = keys.emplace_back();
    if (keyframes[k] == "neutral") continue;
    size_t start = 0;
    while (start <= keyframes[k].size()) {
      const size_t plus = std::min(keyframes[k].find('+', start), keyframes[k].size());
      const std::string spec = keyframes[k].substr(start, plus - start), name = spec.substr(0, spec.find('='));
      double weight = 1;
      if (spec.find('=') != std::string::npos) {
        try {
          size_t used = 0;
          const std::string number = spec.substr(spec.find('=') + 1);
          weight = std::stod(number, &used);
          if (used != number.size()) throw std::invalid_argument("trailing text");
        } catch (const std::exception&) {
          throw std::invalid_argument(fmt::format("keyframes[{}]: expression weight '{}' is not name=number", k, spec));
        }
      }
      if (name.empty()) throw std::invalid_argument(fmt::format("keyframes[{}]: '{}' has an empty name", k, keyframes[k]));
      key[name] += weight;
      if (std::find(t.names.begin(), t.names.end(), name) == t.names.end()) t.names.push_back(name);
      start = plus + 1;
    }
  }
  std::vector<Eigen::VectorXd> vectors;
  for (const auto& key : keys) {
    Eigen::VectorXd v = Eigen::VectorXd::Zero(Eigen::Index(t.names.size()));
    for (size_t n = 0; n < t.names.size(); ++n)
      if (auto it = key.find(t.names[n]); it != key.end()) v[Eigen::Index(n)] = it->second;
    vectors.push_back(v);
  }
  const auto frames = keyframe_expressions(vectors, transition, hold);
  t.weights.resize(Eigen::Index(frames.size()), Eigen::Index(t.names.size()));
  for (size_t f = 0; f < frames.size(); ++f) {
    t.weights.row(Eigen::Index(f)) = frames[f].transpose();
    t.times.push_back(double(f) / fps);
  }
  return t;
}

}  // namespace furrow
