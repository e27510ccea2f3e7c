// Optimal-step non-rigid ICP. Unknowns: X (4n × 3), vertex i's affine map
// [x y z 1]·X_i. Per iteration one sparse least-squares solve of
//   α²‖(M ⊗ G) X‖² + ‖W (D X − U)‖² + β²‖D_L X − U_L‖²
// (M: the source's edge incidence, G = diag(1, 1, 1, γ), D: the source's
// vertices in homogeneous rows, U: closest target points, W: 1 for an
// accepted match, 0 for a rejected one).
#include "nodes/registration/nonrigid_icp.h"

#include <fmt/format.h>

#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>
#include <set>

#include "nodes/bilinear/fit.h"
#include "nodes/registration/surface_locator.h"
#include "nodes/registration/vertex_normals.h"

namespace furrow {

namespace {

void check_mesh(const Eigen::MatrixX3i& F, Eigen::Index nv, const char* which) {
  if (F.rows() == 0 || nv == 0) throw std::invalid_argument(fmt::format("registration: the {} mesh is empty", which));
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (F(t, k) < 0 || F(t, k) >= nv)
        throw std::invalid_argument(fmt::format("registration: {} triangle {} names vertex {}, the mesh has {}", which, t, F(t, k), nv));
}

}  // namespace

Registration register_nonrigid(const Eigen::MatrixX3i& Fs, const Eigen::MatrixX3d& Vs_in, const Eigen::MatrixX3i& Ft,
                               const Eigen::MatrixX3d& Vt_in, const std::vector<std::pair<int, int>>& markers,
                               const NonRigidIcpOptions& o) {
  check_mesh(Fs, Vs_in.rows(), "source");
  check_mesh(Ft, Vt_in.rows(), "target");
  if (markers.size() < 4) throw std::invalid_argument(fmt::format("registration: {} markers; at least 4 are needed", markers.size()));
  for (size_t k = 0; k < markers.size(); ++k) {
    const auto [s, t] = markers[k];
    if (s < 0 || s >= Vs_in.rows())
      throw std::invalid_argument(fmt::format("registration: marker {} names source vertex {}, the source has {}", k, s, Vs_in.rows()));
    if (t < 0 || t >= Vt_in.rows())
      throw std::invalid_argument(fmt::format("registration: marker {} names target vertex {}, the target has {}", k, t, Vt_in.rows()));
  }
  const Eigen::Index n = Vs_in.rows();
  const int nm = int(markers.size());

  // Units: a similarity from the markers, then the target's centre and size.
  Eigen::Matrix3Xd ms(3, nm), mt(3, nm);
  for (int k = 0; k < nm; ++k) ms.col(k) = Vs_in.row(markers[size_t(k)].first).transpose(), mt.col(k) = Vt_in.row(markers[size_t(k)].second).transpose();
  const Similarity sim = umeyama(ms, mt, true);
  const Eigen::RowVector3d centre = Vt_in.colwise().mean();
  const double size = std::sqrt((Vt_in.rowwise() - centre).rowwise().squaredNorm().mean());
  if (!(size > 0)) throw std::invalid_argument("registration: the target has no extent");
  Eigen::MatrixX3d Vs(n, 3);
  for (Eigen::Index i = 0; i < n; ++i) Vs.row(i) = (sim.apply(Vs_in.row(i).transpose()).transpose() - centre) / size;
  const Eigen::MatrixX3d Vt = (Vt_in.rowwise() - centre) / size;
  const SurfaceLocator target(Ft, Vt);
  Eigen::MatrixX3d Ut(nm, 3);
  for (int k = 0; k < nm; ++k) Ut.row(k) = Vt.row(markers[size_t(k)].second);

  std::set<std::pair<int, int>> edge_set;
  for (Eigen::Index t = 0; t < Fs.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = Fs(t, k), b = Fs(t, (k + 1) % 3);
      if (a > b) std::swap(a, b);
      edge_set.insert({a, b});
    }
  const double cos_max = std::cos(o.max_normal_angle * M_PI / 180);

  Eigen::MatrixXd X(4 * n, 3);
  for (Eigen::Index i = 0; i < n; ++i) X.block(4 * i, 0, 4, 3) << Eigen::Matrix3d::Identity(), Eigen::RowVector3d::Zero();
  auto deformed = [&] {
    Eigen::MatrixX3d P(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) P.row(i) = Vs.row(i) * X.block(4 * i, 0, 3, 3) + X.row(4 * i + 3);
    return P;
  };

  Registration r;
  std::vector<uint8_t> accepted(size_t(n), 0);
  Eigen::MatrixX3d U(n, 3);
  auto match = [&](const Eigen::MatrixX3d& P) {
    const Eigen::MatrixX3d normals = vertex_normals(Fs, P);
    double sum = 0;
    int count = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto hit = target.closest(P.row(i).transpose());
      const double d = (hit.point - P.row(i).transpose()).norm();
      const bool ok = !hit.near_border && d <= o.max_distance && std::abs(hit.normal.dot(normals.row(i).transpose())) >= cos_max;
      accepted[size_t(i)] = ok;
      U.row(i) = hit.point.transpose();
      if (ok) sum += d * d, ++count;
    }
    return std::make_pair(count ? std::sqrt(sum / count) : 0.0, count);
  };

  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
  bool analysed = false;
  for (size_t stage = 0; stage < o.stiffness.size(); ++stage) {
    const double alpha = o.stiffness[stage];
    for (int it = 0; it < o.iterations_per_stage; ++it) {
      const auto [rms, count] = match(deformed());
      std::vector<Eigen::Triplet<double>> trip;
      trip.reserve(edge_set.size() * 8 + size_t(n + nm) * 4);
      int row = 0;
      for (auto [a, b] : edge_set) {
        for (int c = 0; c < 4; ++c) {
          const double g = c == 3 ? o.translation_weight : 1.0;
          trip.emplace_back(row, 4 * a + c, alpha * g);
          trip.emplace_back(row, 4 * b + c, -alpha * g);
          ++row;
        }
      }
      Eigen::MatrixXd B = Eigen::MatrixXd::Zero(row + n + nm, 3);
      auto homogeneous_row = [&](int at, Eigen::Index v, double w) {
        for (int c = 0; c < 3; ++c) trip.emplace_back(at, 4 * int(v) + c, w * Vs(v, c));
        trip.emplace_back(at, 4 * int(v) + 3, w);
      };
      // Rejected matches keep their entries at weight 0, so the matrix's
      // pattern never changes and its ordering is computed once.
      for (Eigen::Index i = 0; i < n; ++i, ++row) {
        const double w = accepted[size_t(i)] ? 1.0 : 0.0;
        homogeneous_row(row, i, w);
        B.row(row) = w * U.row(i);
      }
      for (int k = 0; k < nm; ++k, ++row) homogeneous_row(row, markers[size_t(k)].first, o.marker_weight), B.row(row) = o.marker_weight * Ut.row(k);
      Eigen::SparseMatrix<double> A(row, 4 * n);
      A.setFromTriplets(trip.begin(), trip.end());
      const Eigen::SparseMatrix<double> At = A.transpose();
      const Eigen::SparseMatrix<double> normal = At * A;
      if (!analysed) solver.analyzePattern(normal), analysed = true;
      solver.factorize(normal);
      if (solver.info() != Eigen::Success) throw std::runtime_error("registration: the stiffness system could not be factorized");
      X = solver.solve(At * B);
      ++r.report.iterations;
      if (o.progress) o.progress(int(stage), it, rms * size);
    }
  }
  const Eigen::MatrixX3d P = deformed();
  const auto [rms, count] = match(P);
  double mx = 0;
  for (Eigen::Index i = 0; i < n; ++i)
    if (accepted[size_t(i)]) mx = std::max(mx, (U.row(i) - P.row(i)).norm());
  double msum = 0;
  for (int k = 0; k < nm; ++k) msum += (P.row(markers[size_t(k)].first) - Ut.row(k)).squaredNorm();
  r.report.marker_rms = std::sqrt(msum / nm) * size;
  r.report.surface_rms = rms * size;
  r.report.surface_max = mx * size;
  r.report.accepted = double(count) / double(n);
  r.report.scale = sim.scale;
  r.positions = (P * size).rowwise() + centre;
  return r;
}

}  // namespace furrow
