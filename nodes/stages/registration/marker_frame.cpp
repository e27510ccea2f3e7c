#include "nodes/stages/registration/marker_frame.h"

#include <fmt/format.h>

#include <cmath>
#include <stdexcept>

#include "base/geometry/similarity.h"

namespace furrow {

MarkerFrame marker_frame(const Eigen::MatrixX3d& Vs, const Eigen::MatrixX3d& Vt, const std::vector<std::pair<int, int>>& markers,
                         const char* who) {
  if (markers.size() < 4) throw std::invalid_argument(fmt::format("{}: {} markers; at least 4 are needed", who, markers.size()));
  for (size_t k = 0; k < markers.size(); ++k) {
    const auto [s, t] = markers[k];
    if (s < 0 || s >= Vs.rows())
      throw std::invalid_argument(fmt::format("{}: marker {} names source vertex {}, the source has {}", who, k, s, Vs.rows()));
    if (t < 0 || t >= Vt.rows())
      throw std::invalid_argument(fmt::format("{}: marker {} names target vertex {}, the target has {}", who, k, t, Vt.rows()));
  }
  const int nm = int(markers.size());
  Eigen::Matrix3Xd ms(3, nm), mt(3, nm);
  for (int k = 0; k < nm; ++k) ms.col(k) = Vs.row(markers[size_t(k)].first).transpose(), mt.col(k) = Vt.row(markers[size_t(k)].second).transpose();
  const Similarity sim = umeyama(ms, mt, true);
  MarkerFrame f;
  f.centre = Vt.colwise().mean();
  f.size = std::sqrt((Vt.rowwise() - f.centre).rowwise().squaredNorm().mean());
  if (!(f.size > 0)) throw std::invalid_argument(fmt::format("{}: the target has no extent", who));
  f.scale = sim.scale;
  double apart2 = 0;
  double worst = -1;
  for (int k = 0; k < nm; ++k) {
    const double d2 = (sim.apply(ms.col(k)) - mt.col(k)).squaredNorm();
    apart2 += d2;
    if (d2 > worst) worst = d2, f.worst_marker = k;
  }
  const double spread2 = (mt.colwise() - mt.rowwise().mean()).colwise().squaredNorm().mean();
  f.marker_misfit = spread2 > 0 ? std::sqrt(apart2 / nm / spread2) : 0;
  f.source.resize(Vs.rows(), 3);
  for (Eigen::Index i = 0; i < Vs.rows(); ++i) f.source.row(i) = (sim.apply(Vs.row(i).transpose()).transpose() - f.centre) / f.size;
  f.target = (Vt.rowwise() - f.centre) / f.size;
  return f;
}

}  // namespace furrow
