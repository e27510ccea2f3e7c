// Sumner & Popović's correspondence: step 1 is a sparse least-squares
// problem in the source's vertices and fourth vertices, one coordinate at a
// time with one matrix (the transform operator of deformation_transfer.h
// gives each triangle's transform linearly); the marker vertices are known
// and move to the right-hand side. Only the closest-point term changes from
// step to step, on the diagonal, so the pattern is analysed once.
#include "nodes/stages/transfer/sumner_correspondence.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <nanoflann.hpp>

#include "nodes/stages/registration/marker_frame.h"
#include "base/geometry/sparse_cholesky.h"
#include "base/geometry/surface_locator.h"
#include "base/geometry/triangle_measures.h"
#include "base/geometry/vertex_normals.h"
#include "nodes/stages/transfer/deformation_transfer.h"

namespace furrow {

namespace {

using Sparse = Eigen::SparseMatrix<double>;

// Rows T_i − T_j (3 per pair, one per transform column) for every two
// triangles sharing an edge.
Sparse smoothness_operator(const Eigen::MatrixX3i& F, const Sparse& g) {
  std::map<std::pair<int, int>, int> first_triangle;
  std::vector<std::pair<int, int>> adjacent;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = F(t, k), b = F(t, (k + 1) % 3);
      if (a > b) std::swap(a, b);
      auto [it, inserted] = first_triangle.emplace(std::make_pair(a, b), int(t));
      if (!inserted) adjacent.emplace_back(it->second, int(t));
    }
  std::vector<Eigen::Triplet<double>> trip;
  const Eigen::SparseMatrix<double, Eigen::RowMajor> rows = g;
  for (size_t p = 0; p < adjacent.size(); ++p)
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index out = Eigen::Index(3 * p) + c;
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, 3 * adjacent[p].first + c); it; ++it)
        trip.emplace_back(out, it.col(), it.value());
      for (Eigen::SparseMatrix<double, Eigen::RowMajor>::InnerIterator it(rows, 3 * adjacent[p].second + c); it; ++it)
        trip.emplace_back(out, it.col(), -it.value());
    }
  Sparse s(Eigen::Index(3 * adjacent.size()), g.cols());
  s.setFromTriplets(trip.begin(), trip.end());
  return s;
}

// Columns `keep` of the identity: A·selection(keep) takes those columns.
Sparse selection(Eigen::Index n, const std::vector<int>& keep) {
  std::vector<Eigen::Triplet<double>> t;
  for (size_t k = 0; k < keep.size(); ++k) t.emplace_back(keep[k], Eigen::Index(k), 1.0);
  Sparse s(n, Eigen::Index(keep.size()));
  s.setFromTriplets(t.begin(), t.end());
  return s;
}

// For every triangle of `from`, its closest compatible triangle of `to`
// (centroid within `threshold`, normals within 90°), or -1.
std::vector<int> closest_compatible(const Eigen::MatrixX3d& from_c, const Eigen::MatrixX3d& from_n, const Eigen::MatrixX3d& to_c,
                                    const Eigen::MatrixX3d& to_n, double threshold) {
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixX3d, 3, nanoflann::metric_L2_Simple>;
  Tree tree(3, std::cref(to_c), 16);
  tree.index->buildIndex();
  constexpr size_t k = 16;
  std::vector<int> out(size_t(from_c.rows()), -1);
  for (Eigen::Index t = 0; t < from_c.rows(); ++t) {
    std::array<Eigen::Index, k> idx;
    std::array<double, k> d2;
    const Eigen::Vector3d p = from_c.row(t).transpose();
    const size_t found = tree.index->knnSearch(p.data(), k, idx.data(), d2.data());
    for (size_t i = 0; i < found && d2[i] <= threshold * threshold; ++i)  // nearest first
      if (to_n.row(idx[i]).dot(from_n.row(t)) > 0) {
        out[size_t(t)] = int(idx[i]);
        break;
      }
  }
  return out;
}

}  // namespace

SumnerCorrespondence sumner_correspondence(const Eigen::MatrixX3i& Fs, const Eigen::MatrixX3d& Vs_in, const Eigen::MatrixX3i& Ft,
                                           const Eigen::MatrixX3d& Vt_in, const std::vector<std::pair<int, int>>& markers,
                                           const SumnerCorrespondenceOptions& o) {
  const Eigen::Index nv = Vs_in.rows(), nf = Fs.rows();
  const MarkerFrame frame = marker_frame(Vs_in, Vt_in, markers, "correspondence");
  const Eigen::MatrixX3d &Vs = frame.source, &Vt = frame.target;

  // Unknowns: free vertices, then fourth vertices; markers are known (a
  // source vertex that is several markers, as landmarks of a coarse mesh can
  // be, sits at their mean), and so are vertices no triangle uses (nothing
  // would determine them).
  std::map<int, std::pair<Eigen::RowVector3d, int>> marker_at;  // source vertex -> (sum of target points, count)
  for (const auto& [s, t] : markers) {
    auto& [sum, count] = marker_at.try_emplace(s, Eigen::RowVector3d::Zero(), 0).first->second;
    sum += Vt.row(t), ++count;
  }
  std::vector<uint8_t> used(size_t(nv), 0);
  for (Eigen::Index t = 0; t < nf; ++t)
    for (int k = 0; k < 3; ++k) used[size_t(Fs(t, k))] = 1;
  std::vector<int> free_cols, pinned_cols;
  for (int v = 0; v < nv; ++v) (marker_at.count(v) || !used[size_t(v)] ? pinned_cols : free_cols).push_back(v);
  const Eigen::Index free_vertices = Eigen::Index(free_cols.size());
  for (Eigen::Index j = 0; j < nf; ++j) free_cols.push_back(int(nv + j));
  Eigen::MatrixX3d pinned_at(Eigen::Index(pinned_cols.size()), 3);
  for (size_t k = 0; k < pinned_cols.size(); ++k) {
    const int v = pinned_cols[k];
    const auto m = marker_at.find(v);
    pinned_at.row(Eigen::Index(k)) = m != marker_at.end() ? Eigen::RowVector3d(m->second.first / m->second.second) : Eigen::RowVector3d(Vs.row(v));
  }

  const Sparse g = transform_operator(Fs, Vs);
  const Sparse s = smoothness_operator(Fs, g);
  const Sparse normal_full = o.smoothness_weight * Sparse(s.transpose() * s) + o.identity_weight * Sparse(g.transpose() * g);
  const Sparse Pf = selection(nv + nf, free_cols), Pp = selection(nv + nf, pinned_cols);
  const Sparse N_ff = Sparse(Pf.transpose() * normal_full * Pf), N_fp = Sparse(Pf.transpose() * normal_full * Pp);
  // E_I's right-hand side: coordinate r of row (j, c) is δ(r, c).
  Eigen::MatrixX3d identity_rows = Eigen::MatrixX3d::Zero(3 * nf, 3);
  for (Eigen::Index j = 0; j < nf; ++j) identity_rows.block(3 * j, 0, 3, 3).setIdentity();
  const Eigen::MatrixXd rhs_const = o.identity_weight * (Pf.transpose() * (g.transpose() * identity_rows)) - N_fp * pinned_at;

  const SurfaceLocator target(Ft, Vt);
  SparseCholesky chol;
  Eigen::MatrixX3d P = Vs;
  std::vector<double> steps = {0.0};
  steps.insert(steps.end(), o.closest_weights.begin(), o.closest_weights.end());
  for (double wc : steps) {
    Sparse N = N_ff;
    Eigen::MatrixXd rhs = rhs_const;
    if (wc > 0) {
      const Eigen::MatrixX3d normals = vertex_normals(Fs, P);
      for (Eigen::Index k = 0; k < free_vertices; ++k) {
        const int v = free_cols[size_t(k)];
        const SurfacePoint c = target.closest_compatible(P.row(v).transpose(), normals.row(v).transpose(), 0.0);
        if (!c.found()) continue;
        N.coeffRef(k, k) += wc;
        rhs.row(k) += wc * c.point.transpose();
      }
    }
    chol.factorize(N);
    const Eigen::MatrixXd x = chol.solve(rhs);
    for (Eigen::Index k = 0; k < free_vertices; ++k) P.row(free_cols[size_t(k)]) = x.row(k);
    for (size_t k = 0; k < pinned_cols.size(); ++k) P.row(pinned_cols[k]) = pinned_at.row(Eigen::Index(k));
  }

  SumnerCorrespondence out;
  const Eigen::MatrixX3d sc = triangle_centroids(Fs, P), tc = triangle_centroids(Ft, Vt), sn = triangle_normals(Fs, P),
                         tn = triangle_normals(Ft, Vt);
  const double threshold = o.threshold_edges * std::max(mean_edge_length(Fs, P), mean_edge_length(Ft, Vt));
  const std::vector<int> s_to_t = closest_compatible(sc, sn, tc, tn, threshold), t_to_s = closest_compatible(tc, tn, sc, sn, threshold);
  for (size_t i = 0; i < s_to_t.size(); ++i)
    if (s_to_t[i] >= 0) out.pairs.emplace_back(int(i), s_to_t[i]);
    else ++out.unpaired_source;
  for (size_t j = 0; j < t_to_s.size(); ++j)
    if (t_to_s[j] >= 0) out.pairs.emplace_back(t_to_s[j], int(j));
    else ++out.unpaired_target;
  std::sort(out.pairs.begin(), out.pairs.end());
  out.pairs.erase(std::unique(out.pairs.begin(), out.pairs.end()), out.pairs.end());
  out.deformed_source = frame.to_target_units(P);
  return out;
}

}  // namespace furrow
