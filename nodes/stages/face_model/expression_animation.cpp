#include "nodes/stages/face_model/expression_animation.h"

#include <stdexcept>
#include <string>

namespace furrow {

std::vector<Eigen::VectorXd> keyframe_expressions(const std::vector<Eigen::VectorXd>& keys, int transition, int hold) {
  if (keys.empty()) throw std::invalid_argument("keyframe_expressions: no keyframes");
  if (transition < 0 || hold < 0) throw std::invalid_argument("keyframe_expressions: negative frame count");
  if (keys.size() > 1 && hold == 0 && transition == 0)
    throw std::invalid_argument("keyframe_expressions: hold and transition are both 0");
  for (size_t k = 1; k < keys.size(); ++k)
    if (keys[k].size() != keys[0].size())
      throw std::invalid_argument("keyframe_expressions: keyframe " + std::to_string(k) + " has " +
                                  std::to_string(keys[k].size()) + " weights, keyframe 0 has " +
                                  std::to_string(keys[0].size()));
  std::vector<Eigen::VectorXd> frames;
  for (size_t k = 0; k < keys.size(); ++k) {
    // A lone key still gives one frame.
    for (int h = 0; h < std::max(hold, keys.size() == 1 ? 1 : 0); ++h) frames.push_back(keys[k]);
    if (k + 1 == keys.size()) break;
    // Frames strictly between key k and key k+1 (the keys themselves are held).
    for (int i = 1; i <= transition; ++i) {
      const double s = double(i) / double(transition + 1);
      const double eased = s * s * (3 - 2 * s);
      frames.push_back((1 - eased) * keys[k] + eased * keys[k + 1]);
    }
  }
  return frames;
}

}  // namespace furrow
