#pragma once
// Animated wrinkle maps as engines apply them (MetaHuman's wrinkle maps): a
// few maps, one per key expression, blended per frame by weights, instead of
// a wrinkle field per frame. The keys are frames of the animation itself,
// chosen greedily as the frame the keys so far explain worst (column-pivoted
// QR on the frames' wrinkle fields), until `max_keys` or until every frame is
// reproduced within `tolerance` (relative RMS); each frame's weights are the
// least-squares fit of its field by the keys'.
//
//   KeyWrinkles k = choose_key_wrinkles(D, 6, 0.02);   // D: vertices × frames
//   D.col(f) ≈ D(:, k.keys) * k.weights.row(f).transpose()
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <vector>

namespace furrow {

struct KeyWrinkles {
  std::vector<int> keys;     // the frames whose fields are the key maps
  Eigen::MatrixXd weights;   // frames × keys
  double relative_rms = 0;   // ‖D − D_keys W‖ / ‖D‖ over all frames (vertex values, before any map)
};

// Throws std::invalid_argument for max_keys < 1 or no frames. A frame of no
// wrinkles is never a key; all-zero D gives no keys (weights frames × 0).
KeyWrinkles choose_key_wrinkles(const Eigen::MatrixXd& frames, int max_keys, double tolerance);

}  // namespace furrow
