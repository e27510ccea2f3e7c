// Optimal-step non-rigid ICP. Unknowns: X (4n × 3), vertex i's affine map
// [x y z 1]·X_i. Per iteration one sparse least-squares solve of
//   α²‖(M ⊗ G) X‖² + ‖W (D X − U)‖² + β²‖D_L X − U_L‖²
// (M: the source's edge incidence, G = diag(1, 1, 1, γ), D: the source's
// vertices in homogeneous rows, U: closest target points, W: 1 for an
// accepted match, 0 for a rejected one), through its normal equations
//   (α² K + Dᵀ W D + β² D_Lᵀ D_L) X = Dᵀ W U + β² D_Lᵀ U_L,
// K = (M ⊗ G)ᵀ(M ⊗ G) = (graph Laplacian) ⊗ G². K is built once; the
// data and marker terms are 4 × 4 blocks on the diagonal, so each
// iteration only rescales and adds (no product of sparse matrices), and
// the pattern, hence the Cholesky analysis, is the same for all of them.
#include "nodes/registration/nonrigid_icp.h"

#include <fmt/format.h>

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <set>

#include "nodes/registration/marker_frame.h"
#include "nodes/registration/sparse_cholesky.h"
#include "nodes/registration/surface_locator.h"
#include "nodes/registration/triangle_measures.h"
#include "base/vertex_normals.h"

namespace furrow {

namespace {

void check_mesh(const Eigen::MatrixX3i& F, Eigen::Index nv, const char* which) {
  if (F.rows() == 0 || nv == 0) throw std::invalid_argument(fmt::format("registration: the {} mesh is empty", which));
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (F(t, k) < 0 || F(t, k) >= nv)
        throw std::invalid_argument(fmt::format("registration: {} triangle {} names vertex {}, the mesh has {}", which, t, F(t, k), nv));
}

std::vector<std::pair<int, int>> edges_of(const Eigen::MatrixX3i& F) {
  std::set<std::pair<int, int>> edge_set;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = F(t, k), b = F(t, (k + 1) % 3);
      if (a > b) std::swap(a, b);
      edge_set.insert({a, b});
    }
  return {edge_set.begin(), edge_set.end()};
}

// K = Laplacian ⊗ G², with every vertex's full 4 × 4 diagonal block stored
// (zeros included) so that adding the data blocks keeps the pattern.
Eigen::SparseMatrix<double> stiffness_matrix(Eigen::Index n, const std::vector<std::pair<int, int>>& edges, double gamma) {
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(edges.size() * 16 + size_t(n) * 16);
  const double g2[4] = {1, 1, 1, gamma * gamma};
  for (Eigen::Index i = 0; i < n; ++i)
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) t.emplace_back(4 * i + r, 4 * i + c, 0.0);
  for (auto [a, b] : edges)
    for (int c = 0; c < 4; ++c) {
      t.emplace_back(4 * a + c, 4 * a + c, g2[c]);
      t.emplace_back(4 * b + c, 4 * b + c, g2[c]);
      t.emplace_back(4 * a + c, 4 * b + c, -g2[c]);
      t.emplace_back(4 * b + c, 4 * a + c, -g2[c]);
    }
  Eigen::SparseMatrix<double> k(4 * n, 4 * n);
  k.setFromTriplets(t.begin(), t.end());
  return k;
}

// Σ_i w_i h_i h_iᵀ on vertex i's diagonal block, h_i = [v_i; 1]: the data
// term's normal matrix, one weight per vertex (0 keeps the entries).
Eigen::SparseMatrix<double> data_matrix(const Eigen::MatrixX3d& Vs, const Eigen::VectorXd& w) {
  const Eigen::Index n = Vs.rows();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(size_t(n) * 16);
  for (Eigen::Index i = 0; i < n; ++i) {
    const Eigen::Vector4d h(Vs(i, 0), Vs(i, 1), Vs(i, 2), 1.0);
    for (int r = 0; r < 4; ++r)
      for (int c = 0; c < 4; ++c) t.emplace_back(4 * i + r, 4 * i + c, w[i] * h[r] * h[c]);
  }
  Eigen::SparseMatrix<double> d(4 * n, 4 * n);
  d.setFromTriplets(t.begin(), t.end());
  return d;
}

}  // namespace

Registration register_nonrigid(const Eigen::MatrixX3i& Fs, const Eigen::MatrixX3d& Vs_in, const Eigen::MatrixX3i& Ft,
                               const Eigen::MatrixX3d& Vt_in, const std::vector<std::pair<int, int>>& markers,
                               const NonRigidIcpOptions& o) {
  check_mesh(Fs, Vs_in.rows(), "source");
  check_mesh(Ft, Vt_in.rows(), "target");
  const MarkerFrame frame = marker_frame(Vs_in, Vt_in, markers, "registration");
  const Eigen::MatrixX3d &Vs = frame.source, &Vt = frame.target;
  const Eigen::Index n = Vs.rows();
  const int nm = int(markers.size());
  const SurfaceLocator target(Ft, Vt);
  Eigen::MatrixX3d Ut(nm, 3);
  for (int k = 0; k < nm; ++k) Ut.row(k) = Vt.row(markers[size_t(k)].second);
  const double cos_max = std::cos(o.max_normal_angle * M_PI / 180);
  const double border_reach = o.border_tolerance * mean_edge_length(Ft, Vt);

  // The constant parts of the normal equations.
  const Eigen::SparseMatrix<double> K = stiffness_matrix(n, edges_of(Fs), o.translation_weight);
  Eigen::VectorXd marker_w = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < nm; ++k) marker_w[markers[size_t(k)].first] += o.marker_weight * o.marker_weight;
  const Eigen::SparseMatrix<double> L = data_matrix(Vs, marker_w);
  Eigen::MatrixXd marker_rhs = Eigen::MatrixXd::Zero(4 * n, 3);
  for (int k = 0; k < nm; ++k) {
    const int v = markers[size_t(k)].first;
    const Eigen::Vector4d h(Vs(v, 0), Vs(v, 1), Vs(v, 2), 1.0);
    marker_rhs.middleRows(4 * v, 4) += o.marker_weight * o.marker_weight * h * Ut.row(k);
  }

  Eigen::MatrixXd X(4 * n, 3);
  for (Eigen::Index i = 0; i < n; ++i) X.block(4 * i, 0, 4, 3) << Eigen::Matrix3d::Identity(), Eigen::RowVector3d::Zero();
  auto deformed = [&] {
    Eigen::MatrixX3d P(n, 3);
    for (Eigen::Index i = 0; i < n; ++i) P.row(i) = Vs.row(i) * X.block(4 * i, 0, 3, 3) + X.row(4 * i + 3);
    return P;
  };

  Registration r;
  Eigen::VectorXd accepted = Eigen::VectorXd::Zero(n);  // W's diagonal: 1 accepted, 0 rejected
  std::vector<uint8_t> beyond(size_t(n), 0);
  Eigen::MatrixX3d U(n, 3);
  Eigen::VectorXd distance(n);
  auto match = [&](const Eigen::MatrixX3d& P) {
    const Eigen::MatrixX3d normals = vertex_normals(Fs, P);
    double sum = 0;
    int count = 0;
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto hit = target.closest(P.row(i).transpose());
      const double d = (hit.point - P.row(i).transpose()).norm();
      const bool off_border = hit.beyond_border && d > border_reach;
      const bool ok = !off_border && d <= o.max_distance && std::abs(hit.normal.dot(normals.row(i).transpose())) >= cos_max;
      accepted[i] = ok ? 1.0 : 0.0;
      beyond[size_t(i)] = off_border;
      U.row(i) = hit.point.transpose();
      distance[i] = d;
      if (ok) sum += d * d, ++count;
    }
    return count ? std::sqrt(sum / count) : 0.0;
  };

  SparseCholesky solver(o.supernodal ? SparseCholesky::Method::supernodal : SparseCholesky::Method::simplicial);
  for (size_t stage = 0; stage < o.stiffness.size(); ++stage) {
    const double alpha = o.stiffness[stage];
    for (int it = 0; it < o.iterations_per_stage; ++it) {
      const double rms = match(deformed());
      const Eigen::SparseMatrix<double> normal = (alpha * alpha) * K + data_matrix(Vs, accepted) + L;
      Eigen::MatrixXd rhs = marker_rhs;
      for (Eigen::Index i = 0; i < n; ++i)
        if (accepted[i] > 0) {
          const Eigen::Vector4d h(Vs(i, 0), Vs(i, 1), Vs(i, 2), 1.0);
          rhs.middleRows(4 * i, 4) += h * U.row(i);
        }
      try {
        solver.factorize(normal);
      } catch (const std::runtime_error&) {
        throw std::runtime_error("registration: the stiffness system could not be factorized");
      }
      X = solver.solve(rhs);
      ++r.report.iterations;
      if (o.progress) o.progress(int(stage), it, rms * frame.size);
    }
  }
  const Eigen::MatrixX3d P = deformed();
  const double accepted_rms = match(P);
  double msum = 0;
  for (int k = 0; k < nm; ++k) msum += (P.row(markers[size_t(k)].first) - Ut.row(k)).squaredNorm();
  r.report.marker_rms = std::sqrt(msum / nm) * frame.size;
  r.report.surface_rms = std::sqrt(distance.squaredNorm() / double(n)) * frame.size;
  r.report.surface_max = distance.maxCoeff() * frame.size;
  r.report.accepted_rms = accepted_rms * frame.size;
  r.report.rejected_fraction = 1 - accepted.sum() / double(n);
  r.report.beyond_border_fraction = double(std::count(beyond.begin(), beyond.end(), 1)) / double(n);
  r.report.scale = frame.scale;
  r.positions = frame.to_target_units(P);
  return r;
}

}  // namespace furrow
