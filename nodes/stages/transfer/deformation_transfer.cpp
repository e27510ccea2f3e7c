// Sumner & Popović's deformation transfer as one sparse least-squares
// system per target mesh: rows are the entries of each triangle's transform
// T_j = W_j · V_j⁻¹ (W_j the unknown frame, V_j the rest frame), columns the
// free vertices and the fourth vertices; pinned vertices move to the
// right-hand side; a weighted triangle's rows are scaled by √weight. AᵀA is
// factorized once (SimplicialLDLT).
#include "nodes/stages/transfer/deformation_transfer.h"

#include <fmt/format.h>

#include <Eigen/SparseCholesky>
#include <atomic>
#include <cmath>

#include "base/geometry/mesh_pieces.h"

namespace furrow {

Eigen::Matrix3d triangle_frame(const Eigen::Vector3d& a, const Eigen::Vector3d& b, const Eigen::Vector3d& c) {
  const Eigen::Vector3d e1 = b - a, e2 = c - a, n = e1.cross(e2);
  const double len = n.norm();
  Eigen::Matrix3d f;
  f.col(0) = e1, f.col(1) = e2;
  f.col(2) = len > 0 ? Eigen::Vector3d(n / std::sqrt(len)) : Eigen::Vector3d::Zero();
  return f;
}

namespace {

void check_mesh(const Eigen::MatrixX3i& F, Eigen::Index nv, const char* who) {
  if (F.rows() == 0) throw std::invalid_argument(fmt::format("{}: the mesh has no triangles", who));
  for (Eigen::Index j = 0; j < F.rows(); ++j)
    for (int k = 0; k < 3; ++k)
      if (F(j, k) < 0 || F(j, k) >= nv)
        throw std::invalid_argument(fmt::format("{}: triangle {} names vertex {}, the mesh has {}", who, j, F(j, k), nv));
}

// Inverse of the rest frame, or DegenerateTriangle. The test is relative to
// the triangle's size, so units do not matter.
Eigen::Matrix3d inverse_frame(const Eigen::Matrix3d& frame, int j, const char* who) {
  const double scale = std::max(frame.col(0).squaredNorm(), frame.col(1).squaredNorm());
  const double det = frame.determinant();
  if (!(scale > 0) || !(std::abs(det) > 1e-12 * std::pow(scale, 1.5)))
    throw DegenerateTriangle(j, fmt::format("{}: triangle {} is degenerate (zero area)", who, j));
  return frame.inverse();
}

Eigen::Vector3d row3(const Eigen::MatrixX3d& m, int i) { return m.row(i).transpose(); }

}  // namespace

TriangleTransforms deformation_gradients(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest,
                                         const Eigen::MatrixX3d& deformed, int* degenerate) {
  if (rest.rows() != deformed.rows())
    throw std::invalid_argument(fmt::format("deformation gradients: rest has {} vertices, deformed {}", rest.rows(), deformed.rows()));
  check_mesh(F, rest.rows(), "deformation gradients");
  TriangleTransforms q(size_t(F.rows()));
  if (degenerate) *degenerate = 0;
  for (Eigen::Index j = 0; j < F.rows(); ++j) {
    Eigen::Matrix3d v_inv;
    try {
      v_inv = inverse_frame(triangle_frame(row3(rest, F(j, 0)), row3(rest, F(j, 1)), row3(rest, F(j, 2))), int(j), "deformation gradients");
    } catch (const DegenerateTriangle&) {
      if (!degenerate) throw;
      ++*degenerate;
      q[size_t(j)] = Eigen::Matrix3d::Identity();
      continue;
    }
    q[size_t(j)] = triangle_frame(row3(deformed, F(j, 0)), row3(deformed, F(j, 1)), row3(deformed, F(j, 2))) * v_inv;
  }
  return q;
}

TriangleTransforms temporally_blended(const TriangleTransforms& source, const TriangleTransforms& previous, double lambda) {
  if (previous.empty()) return source;
  if (previous.size() != source.size())
    throw std::invalid_argument(fmt::format("temporal transfer: {} previous transforms for {} triangles", previous.size(), source.size()));
  if (!(lambda >= 0)) throw std::invalid_argument(fmt::format("temporal transfer: lambda {} is negative", lambda));
  TriangleTransforms out(source.size());
  for (size_t j = 0; j < source.size(); ++j) out[j] = (source[j] + lambda * previous[j]) / (1 + lambda);
  return out;
}

struct DeformationTransfer::Impl {
  int nv = 0, nf = 0;
  std::vector<int> pinned;
  std::vector<int> column;                  // per vertex: its unknown's column, or -1 when pinned
  std::vector<int> pinned_slot;             // per vertex: its row in pinned_positions, or -1
  Eigen::SparseMatrix<double> A;            // 3F × unknowns (free vertices, then fourth vertices)
  Eigen::SparseMatrix<double> A_pinned;     // 3F × pinned count
  Eigen::VectorXd row_scale;                // per triangle: √weight, applied to its rows
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver;
};

Eigen::SparseMatrix<double> transform_operator(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest) {
  check_mesh(F, rest.rows(), "deformation transfer");
  const Eigen::Index nv = rest.rows(), nf = F.rows();
  std::vector<Eigen::Triplet<double>> t;
  t.reserve(size_t(nf) * 12);
  for (Eigen::Index j = 0; j < nf; ++j) {
    const Eigen::Matrix3d v_inv =
        inverse_frame(triangle_frame(row3(rest, F(j, 0)), row3(rest, F(j, 1)), row3(rest, F(j, 2))), int(j), "deformation transfer");
    // Row (j, c) of T_j's coordinate r: Σ_k W(r,k)·V⁻¹(k,c) with W's columns
    // x_b − x_a, x_c − x_a, x_4 − x_a: coefficients V⁻¹(0,c), V⁻¹(1,c),
    // V⁻¹(2,c) and minus their sum on x_a.
    for (int c = 0; c < 3; ++c) {
      const Eigen::Index row = 3 * j + c;
      t.emplace_back(row, F(j, 0), -(v_inv(0, c) + v_inv(1, c) + v_inv(2, c)));
      t.emplace_back(row, F(j, 1), v_inv(0, c));
      t.emplace_back(row, F(j, 2), v_inv(1, c));
      t.emplace_back(row, nv + j, v_inv(2, c));
    }
  }
  Eigen::SparseMatrix<double> g(3 * nf, nv + nf);
  g.setFromTriplets(t.begin(), t.end());
  return g;
}


DeformationTransfer::DeformationTransfer(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest, std::vector<int> pinned,
                                         const Eigen::VectorXd& weights)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.nv = int(rest.rows()), m.nf = int(F.rows());
  check_mesh(F, rest.rows(), "deformation transfer");
  if (weights.size() != 0 && weights.size() != m.nf)
    throw std::invalid_argument(fmt::format("deformation transfer: {} weights for {} triangles", weights.size(), m.nf));
  for (Eigen::Index j = 0; j < weights.size(); ++j)
    if (!(weights[j] > 0)) throw std::invalid_argument(fmt::format("deformation transfer: triangle {} has weight {}", j, weights[j]));
  if (pinned.empty())  // the lowest vertex of each connected piece: every piece held at one point
    for (const std::vector<int>& piece : mesh_pieces(F, rest).vertices) pinned.push_back(piece.front());
  m.column.assign(size_t(m.nv), 0);
  m.pinned_slot.assign(size_t(m.nv), -1);
  for (size_t k = 0; k < pinned.size(); ++k) {
    const int v = pinned[k];
    if (v < 0 || v >= m.nv) throw std::invalid_argument(fmt::format("deformation transfer: pinned vertex {} is out of range (0..{})", v, m.nv - 1));
    if (m.pinned_slot[size_t(v)] >= 0) throw std::invalid_argument(fmt::format("deformation transfer: vertex {} is pinned twice", v));
    m.pinned_slot[size_t(v)] = int(k);
  }
  m.pinned = std::move(pinned);
  int free = 0;
  for (int v = 0; v < m.nv; ++v) m.column[size_t(v)] = m.pinned_slot[size_t(v)] >= 0 ? -1 : free++;
  const int unknowns = free + m.nf;

  // Split the transform operator's vertex columns into free unknowns and
  // pinned ones; a triangle's rows are scaled by √weight.
  const Eigen::SparseMatrix<double> g = transform_operator(F, rest);
  std::vector<Eigen::Triplet<double>> a, ap;
  a.reserve(size_t(g.nonZeros()));
  for (int col = 0; col < g.outerSize(); ++col)
    for (Eigen::SparseMatrix<double>::InnerIterator it(g, col); it; ++it) {
      const double w = weights.size() ? std::sqrt(weights[it.row() / 3]) : 1.0;
      if (col >= m.nv) a.emplace_back(it.row(), free + (col - m.nv), w * it.value());
      else if (m.column[size_t(col)] >= 0) a.emplace_back(it.row(), m.column[size_t(col)], w * it.value());
      else ap.emplace_back(it.row(), m.pinned_slot[size_t(col)], w * it.value());
    }
  m.row_scale = weights.size() ? Eigen::VectorXd(weights.cwiseSqrt()) : Eigen::VectorXd::Ones(m.nf);
  m.A.resize(3 * m.nf, unknowns);
  m.A.setFromTriplets(a.begin(), a.end());
  m.A_pinned.resize(3 * m.nf, Eigen::Index(m.pinned.size()));
  m.A_pinned.setFromTriplets(ap.begin(), ap.end());
  const Eigen::SparseMatrix<double> normal = Eigen::SparseMatrix<double>(m.A.transpose()) * m.A;
  m.solver.compute(normal);
  factorization_count().fetch_add(1, std::memory_order_relaxed);
  if (m.solver.info() != Eigen::Success)
    throw std::invalid_argument("deformation transfer: the system is singular (a part of the mesh with no pinned vertex and no triangle?)");
}

DeformationTransfer::~DeformationTransfer() = default;
DeformationTransfer::DeformationTransfer(DeformationTransfer&&) noexcept = default;
DeformationTransfer& DeformationTransfer::operator=(DeformationTransfer&&) noexcept = default;

std::atomic<long>& DeformationTransfer::factorization_count() {
  static std::atomic<long> n{0};
  return n;
}
long DeformationTransfer::factorizations() { return factorization_count().load(); }

int DeformationTransfer::vertices() const { return impl_->nv; }
int DeformationTransfer::triangles() const { return impl_->nf; }
const std::vector<int>& DeformationTransfer::pinned() const { return impl_->pinned; }

Eigen::MatrixX3d DeformationTransfer::solve(const TriangleTransforms& transforms, const Eigen::MatrixX3d& pinned_positions,
                                            const std::vector<int>& correspondence) const {
  const Impl& m = *impl_;
  if (pinned_positions.rows() != Eigen::Index(m.pinned.size()))
    throw std::invalid_argument(fmt::format("deformation transfer: {} pinned positions for {} pinned vertices",
                                            pinned_positions.rows(), m.pinned.size()));
  if (correspondence.empty() && transforms.size() != size_t(m.nf))
    throw std::invalid_argument(fmt::format("deformation transfer: {} transforms for {} triangles", transforms.size(), m.nf));
  if (!correspondence.empty() && correspondence.size() != size_t(m.nf))
    throw std::invalid_argument(fmt::format("deformation transfer: a correspondence of {} entries for {} triangles",
                                            correspondence.size(), m.nf));
  // B's row (j, c), column r: T_j(r, c) of the transform triangle j should take.
  Eigen::MatrixXd B(3 * m.nf, 3);
  for (int j = 0; j < m.nf; ++j) {
    const int src = correspondence.empty() ? j : correspondence[size_t(j)];
    if (src < 0 || size_t(src) >= transforms.size())
      throw std::invalid_argument(fmt::format("deformation transfer: triangle {} corresponds to transform {}, there are {}", j, src,
                                              transforms.size()));
    const Eigen::Matrix3d& q = transforms[size_t(src)];
    for (int c = 0; c < 3; ++c) B.row(3 * j + c) = m.row_scale[j] * q.col(c).transpose();
  }
  const Eigen::MatrixXd rhs = m.A.transpose() * (B - m.A_pinned * pinned_positions);
  const Eigen::MatrixXd x = m.solver.solve(rhs);
  Eigen::MatrixX3d out(m.nv, 3);
  for (int v = 0; v < m.nv; ++v)
    if (m.column[size_t(v)] >= 0) out.row(v) = x.row(m.column[size_t(v)]);
    else out.row(v) = pinned_positions.row(m.pinned_slot[size_t(v)]);
  return out;
}

}  // namespace furrow
