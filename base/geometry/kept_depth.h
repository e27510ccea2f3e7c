#pragma once
// How much of a displacement field an estimate keeps, in the vertex domain:
// the least-squares slope of the estimate against the truth (1 = all of the
// depth, 0.5 = furrows half as deep) and the RMS of the difference. Both
// over the vertices given; the slope is that of the line through the origin
// (a displacement of zero stays zero), Σ e·t / Σ t².
#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

namespace furrow {

struct KeptDepth {
  double kept = 0;  // slope of estimate against truth
  double rms = 0;   // RMS of estimate − truth
  double truth_rms = 0;
  double estimate_rms = 0;
};

// Accumulates over several fields (frames) so that the slope is one fit over
// all of them, not a mean of per-frame slopes (frames without wrinkles would
// give noise).
class KeptDepthSum {
 public:
  void add(const Eigen::VectorXd& estimate, const Eigen::VectorXd& truth) {
    if (estimate.size() != truth.size())
      throw std::invalid_argument("kept depth: " + std::to_string(estimate.size()) + " estimated values for " +
                                  std::to_string(truth.size()) + " true ones");
    et_ += estimate.dot(truth), tt_ += truth.squaredNorm(), ee_ += (estimate - truth).squaredNorm();
    ss_ += estimate.squaredNorm();
    n_ += double(truth.size());
  }
  KeptDepth result() const {
    KeptDepth k;
    if (n_ == 0) return k;
    k.kept = tt_ > 0 ? et_ / tt_ : 0.0;
    k.rms = std::sqrt(ee_ / n_);
    k.truth_rms = std::sqrt(tt_ / n_);
    k.estimate_rms = std::sqrt(ss_ / n_);
    return k;
  }

 private:
  double et_ = 0, tt_ = 0, ee_ = 0, ss_ = 0, n_ = 0;
};

inline KeptDepth kept_depth(const Eigen::VectorXd& estimate, const Eigen::VectorXd& truth) {
  KeptDepthSum s;
  s.add(estimate, truth);
  return s.result();
}

}  // namespace furrow
