#pragma once
// Wrinkle transfer over a sequence (paper 6.3): frames in order through one
// WrinkleTransfer, Eq. 15 carrying each frame's wrinkle transforms into the
// next (Eq. 14 with lambda 0), the result's displacement along the target
// frame's normals, the frame-to-frame jitter of that displacement (Fig. 9)
// and how much of the reference's wrinkles the target keeps (Fig. 7).
//
//   WrinkleSequence seq(transfer, target_F, target_neutral.rows(), 0.2);
//   for each frame: WrinkledFrame w = seq.next(target_e, reference_coarse, reference_wrinkled);
//   seq.temporal_jitter(); seq.comparison().kept();
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>

#include "nodes/stages/transfer/wrinkle_transfer.h"

namespace furrow {

struct WrinkledFrame {
  Eigen::MatrixX3d positions;    // T'_{e+w}
  Eigen::VectorXd displacement;  // (T'_{e+w} − T'_e) along T'_e's vertex normals
  Eigen::VectorXd reference;     // the reference's own wrinkle at each vertex (WrinkleTransfer::reference_wrinkle)
};

class WrinkleSequence {
 public:
  // `transfer` must outlive the sequence; `target_F` and `target_vertices`
  // are its target's triangles and vertex count.
  WrinkleSequence(const WrinkleTransfer& transfer, Eigen::MatrixX3i target_F, Eigen::Index target_vertices, double lambda);

  // The next frame: T'_e (the target's topology), Ŝ_e and Ŝ_{e+w}. Throws
  // std::invalid_argument when T'_e's vertex count is not the target's.
  WrinkledFrame next(const Eigen::MatrixX3d& target_expression, const Eigen::MatrixX3d& reference_coarse,
                     const Eigen::MatrixX3d& reference_wrinkled);

  // Per-vertex gain on what reaches the target (region gains placed on the
  // target's own face regions, region_gain_field): each frame's result
  // becomes T'_e + g·(T'_{e+w} − T'_e). Scaling after the solve keeps a
  // region's scaling exact and the rest untouched, where a gain on the
  // reference's map alone would reach the target through the solve's
  // least squares, smeared (a region off kept 4-11% of its wrinkles, 2-5%
  // leaked outside). comparison() measures the transfer before the gain;
  // the jitter, what comes out. Empty (the default): no gain. Throws
  // std::invalid_argument when the size is not the target's vertex count.
  void set_gain(Eigen::VectorXd gain);
  // A registration per frame, as the paper's (WrinkleTransfer::jittered_anchors):
  // RMS `sigma` in reference units, frame f's field drawn from seed + f. 0: one registration.
  void set_registration_jitter(double sigma, uint64_t seed) { jitter_sigma_ = sigma, jitter_seed_ = seed; }

  size_t frames() const { return frames_; }
  // Mean RMS change of the displacement from one frame to the next (0 for one frame).
  double temporal_jitter() const { return frames_ > 1 ? jitter_sum_ / double(frames_ - 1) : 0.0; }
  // The target's wrinkles against the reference's at its vertices, summed over the frames.
  const WrinkleComparison& comparison() const { return comparison_; }

 private:
  const WrinkleTransfer& transfer_;
  Eigen::MatrixX3i target_F_;
  Eigen::Index target_vertices_;
  double lambda_;
  TriangleTransforms previous_;
  Eigen::VectorXd last_;
  Eigen::VectorXd gain_;
  size_t frames_ = 0;
  double jitter_sigma_ = 0;
  uint64_t jitter_seed_ = 0;
  double jitter_sum_ = 0;
  WrinkleComparison comparison_;
};

}  // namespace furrow
