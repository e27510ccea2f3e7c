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
#include "nodes/stages/registration/nonrigid_icp.h"

#include <fmt/format.h>

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <set>

#include "nodes/stages/registration/marker_frame.h"
#include "base/geometry/sparse_cholesky.h"
#include "base/geometry/surface_locator.h"
#include "base/geometry/triangle_measures.h"
#include "base/geometry/vertex_normals.h"

namespace furrow {

namespace {

void check_mesh(const Eigen::MatrixX3i& F, Eigen::Index nv, const char* which) {
  if (F.rows() == 0 || nv == 0) throw std::invalid_argument(fmt::format("registration: the {} mesh is empty", which));
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k)
      if (F(t, k) < 0 || F(t, k) >= nv)
        throw std::invalid_argument(fmt::format("registration: {} triangle {} names vertex {}, the mesh has {}", which, t, F(t, k), nv));
}

// A source vertex in no triangle has no stiffness term: nothing holds its
// transform and the system is singular. Said up front, with the fix.
void check_every_vertex_used(const Eigen::MatrixX3i& F, Eigen::Index nv) {
  std::vector<char> used(size_t(nv), 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) used[size_t(F(t, k))] = 1;
  const auto unused = std::count(used.begin(), used.end(), 0);
  if (unused == 0) return;
  const auto first = std::find(used.begin(), used.end(), 0) - used.begin();
  throw std::invalid_argument(fmt::format(
      "registration: {} of the source's vertices are in no triangle (the first: vertex {}), so nothing holds them; "
      "drop them when loading (mesh.load's drop_unreferenced, on by default)",
      unused, first));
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

// The markers' constant part of the normal equations: β² h hᵀ on each
// marker vertex's block, and β² h uᵀ on the right-hand side.
struct MarkerTerms {
  Eigen::SparseMatrix<double> normal;
  Eigen::MatrixXd rhs;
};
MarkerTerms marker_terms(const Eigen::MatrixX3d& Vs, const std::vector<std::pair<int, int>>& markers, const Eigen::MatrixX3d& Ut,
                         double weight) {
  const Eigen::Index n = Vs.rows();
  Eigen::VectorXd marker_w = Eigen::VectorXd::Zero(n);
  for (size_t k = 0; k < markers.size(); ++k) marker_w[markers[k].first] += weight * weight;
  MarkerTerms m{data_matrix(Vs, marker_w), Eigen::MatrixXd::Zero(4 * n, 3)};
  for (size_t k = 0; k < markers.size(); ++k) {
    const int v = markers[k].first;
    const Eigen::Vector4d h(Vs(v, 0), Vs(v, 1), Vs(v, 2), 1.0);
    m.rhs.middleRows(4 * v, 4) += weight * weight * h * Ut.row(Eigen::Index(k));
  }
  return m;
}

// The source under the per-vertex affine transforms X (4 rows per vertex).
Eigen::MatrixX3d deformed(const Eigen::MatrixX3d& Vs, const Eigen::MatrixXd& X) {
  Eigen::MatrixX3d P(Vs.rows(), 3);
  for (Eigen::Index i = 0; i < Vs.rows(); ++i) P.row(i) = Vs.row(i) * X.block(4 * i, 0, 3, 3) + X.row(4 * i + 3);
  return P;
}

// Each deformed source vertex's closest target point, and whether the match
// is accepted (near enough, normals agreeing, not off the target's border).
struct Matches {
  Eigen::VectorXd accepted;     // W's diagonal: 1 accepted, 0 rejected
  std::vector<uint8_t> beyond;  // matched past the target's border
  Eigen::MatrixX3d points;
  Eigen::VectorXd distance;
  double accepted_rms = 0;
};
Matches closest_matches(const SurfaceLocator& target, const Eigen::MatrixX3i& Fs, const Eigen::MatrixX3d& P, double cos_max,
                        double border_reach, double max_distance) {
  const Eigen::Index n = P.rows();
  Matches m{Eigen::VectorXd::Zero(n), std::vector<uint8_t>(size_t(n), 0), Eigen::MatrixX3d(n, 3), Eigen::VectorXd(n), 0};
  const Eigen::MatrixX3d normals = vertex_normals(Fs, P);
  double sum = 0;
  int count = 0;
  for (Eigen::Index i = 0; i < n; ++i) {
    const auto hit = target.closest(P.row(i).transpose());
    const double d = (hit.point - P.row(i).transpose()).norm();
    const bool off_border = hit.beyond_border && d > border_reach;
    const bool ok = !off_border && d <= max_distance && std::abs(hit.normal.dot(normals.row(i).transpose())) >= cos_max;
    m.accepted[i] = ok ? 1.0 : 0.0;
    m.beyond[size_t(i)] = off_border;
    m.points.row(i) = hit.point.transpose();
    m.distance[i] = d;
    if (ok) sum += d * d, ++count;
  }
  m.accepted_rms = count ? std::sqrt(sum / count) : 0.0;
  return m;
}

}  // namespace

Registration register_nonrigid(const Eigen::MatrixX3i& Fs, const Eigen::MatrixX3d& Vs_in, const Eigen::MatrixX3i& Ft,
                               const Eigen::MatrixX3d& Vt_in, const std::vector<std::pair<int, int>>& markers,
                               const NonRigidIcpOptions& o) {
  check_mesh(Fs, Vs_in.rows(), "source");
  check_mesh(Ft, Vt_in.rows(), "target");
  check_every_vertex_used(Fs, Vs_in.rows());
  const MarkerFrame frame = marker_frame(Vs_in, Vt_in, markers, "registration");
  // Markers on other points of the two faces (a list in another order, a
  // typo) give a registration that looks fine by its own measures and puts
  // the expression in the wrong place: refused here.
  if (frame.marker_misfit > kMarkerMisfitLimit)
    throw std::invalid_argument(fmt::format(
        "registration: the markers are not the same points on the two faces: after the best similarity they stay {:.2f} "
        "of their spread apart (the same points on two people: 0.03-0.12), marker {} (source vertex {}, target vertex {}) "
        "the farthest; check that both landmark lists are in the same (iBUG 68) order",
        frame.marker_misfit, frame.worst_marker, markers[size_t(frame.worst_marker)].first,
        markers[size_t(frame.worst_marker)].second));
  const Eigen::MatrixX3d &Vs = frame.source, &Vt = frame.target;
  const Eigen::Index n = Vs.rows();
  const int nm = int(markers.size());
  const SurfaceLocator target(Ft, Vt);
  Eigen::MatrixX3d Ut(nm, 3);
  for (int k = 0; k < nm; ++k) Ut.row(k) = Vt.row(markers[size_t(k)].second);
  const double cos_max = std::cos(o.max_normal_angle * M_PI / 180);
  const double border_reach = o.border_tolerance * mean_edge_length(Ft, Vt);
  auto match = [&](const Eigen::MatrixX3d& P) { return closest_matches(target, Fs, P, cos_max, border_reach, o.max_distance); };

  // The constant parts of the normal equations.
  const Eigen::SparseMatrix<double> K = stiffness_matrix(n, edges_of(Fs), o.translation_weight);
  const MarkerTerms marker = marker_terms(Vs, markers, Ut, o.marker_weight);

  Eigen::MatrixXd X(4 * n, 3);
  for (Eigen::Index i = 0; i < n; ++i) X.block(4 * i, 0, 4, 3) << Eigen::Matrix3d::Identity(), Eigen::RowVector3d::Zero();
  Registration r;
  SparseCholesky solver(o.supernodal ? SparseCholesky::Method::supernodal : SparseCholesky::Method::simplicial);
  for (size_t stage = 0; stage < o.stiffness.size(); ++stage) {
    const double alpha = o.stiffness[stage];
    for (int it = 0; it < o.iterations_per_stage; ++it) {
      const Matches m = match(deformed(Vs, X));
      const Eigen::SparseMatrix<double> normal = (alpha * alpha) * K + data_matrix(Vs, m.accepted) + marker.normal;
      Eigen::MatrixXd rhs = marker.rhs;
      for (Eigen::Index i = 0; i < n; ++i)
        if (m.accepted[i] > 0) {
          const Eigen::Vector4d h(Vs(i, 0), Vs(i, 1), Vs(i, 2), 1.0);
          rhs.middleRows(4 * i, 4) += h * m.points.row(i);
        }
      try {
        solver.factorize(normal);
      } catch (const std::runtime_error&) {
        throw std::runtime_error(
            "registration: the stiffness system could not be factorized (a piece of the source with no marker and no "
            "match on the target, such as an eyeball or teeth beside the skin: mesh.split_pieces takes them off, as "
            "graphs/lib/target_mesh.yaml does; or degenerate triangles)");
      }
      X = solver.solve(rhs);
      ++r.report.iterations;
      if (o.progress) o.progress(int(stage), it, m.accepted_rms * frame.size);
    }
  }
  const Eigen::MatrixX3d P = deformed(Vs, X);
  const Matches last = match(P);
  double msum = 0;
  for (int k = 0; k < nm; ++k) msum += (P.row(markers[size_t(k)].first) - Ut.row(k)).squaredNorm();
  r.report.marker_rms = std::sqrt(msum / nm) * frame.size;
  r.report.surface_rms = std::sqrt(last.distance.squaredNorm() / double(n)) * frame.size;
  r.report.surface_max = last.distance.maxCoeff() * frame.size;
  r.report.accepted_rms = last.accepted_rms * frame.size;
  r.report.rejected_fraction = 1 - last.accepted.sum() / double(n);
  r.report.beyond_border_fraction = double(std::count(last.beyond.begin(), last.beyond.end(), 1)) / double(n);
  r.report.scale = frame.scale;
  r.report.marker_misfit = frame.marker_misfit;
  r.report.worst_marker = frame.worst_marker;
  r.positions = frame.to_target_units(P);
  return r;
}

}  // namespace furrow
