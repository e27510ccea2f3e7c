#include "nodes/stages/transfer/expression_transfer.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include <nanoflann.hpp>

#include "base/geometry/surface_locator.h"
#include "nodes/stages/transfer/sumner_correspondence.h"
#include "base/geometry/triangle_measures.h"
#include "base/geometry/unit_ratio.h"

namespace furrow {

namespace {

// Deformation transfer fixes shapes up to a translation: move the result so
// its mean displacement from the reference neutral is the registered
// pair's. S̃_n and S̃_e are one set of points carried along with the
// target, so that displacement is the expression's own.
// The registered pair is in the target's units: a target in mm moves the
// registered points ten times as far as the reference (in cm) moves, so
// that displacement is taken back into the reference's units first.
Eigen::MatrixX3d place(const Eigen::MatrixX3d& solved, const Eigen::MatrixX3d& rest, const Eigen::MatrixX3d& registered_neutral,
                       const Eigen::MatrixX3d& registered_expression) {
  auto radius = [](const Eigen::MatrixX3d& V) { return std::sqrt((V.rowwise() - V.colwise().mean()).rowwise().squaredNorm().mean()); };
  const double units = unit_ratio(radius(registered_neutral) / std::max(radius(rest), 1e-300)).ratio;  // target units per reference unit
  const Eigen::RowVector3d want = (registered_expression - registered_neutral).colwise().mean() / units;
  const Eigen::RowVector3d have = (solved - rest).colwise().mean();
  return solved.rowwise() + (want - have);
}

Eigen::MatrixX3d pins_of(const DeformationTransfer& dt, const MeshArrays& S) {
  Eigen::MatrixX3d pins(Eigen::Index(dt.pinned().size()), 3);
  for (size_t k = 0; k < dt.pinned().size(); ++k) pins.row(Eigen::Index(k)) = S.V.row(dt.pinned()[k]);
  return pins;
}

}  // namespace

std::vector<SurfacePoint> closest_on(const MeshArrays& Tn, const Eigen::MatrixX3d& Sn) {
  const SurfaceLocator where(Tn.F, Tn.V);
  std::vector<SurfacePoint> out(size_t(Sn.rows()));
  for (Eigen::Index i = 0; i < Sn.rows(); ++i) out[size_t(i)] = where.closest(Sn.row(i).transpose());
  return out;
}

Eigen::MatrixX3d registered_expression(const MeshArrays& Tn, const Eigen::MatrixX3d& Te, const Eigen::MatrixX3d& Sn,
                                       const std::vector<SurfacePoint>& closest, double reach) {
  if (Te.rows() != Tn.V.rows())
    throw std::invalid_argument(fmt::format("registered expression: the target expression has {} vertices, its neutral {}", Te.rows(),
                                            Tn.V.rows()));
  if (closest.size() != size_t(Sn.rows()))
    throw std::invalid_argument(fmt::format("registered expression: {} closest points for {} registered vertices", closest.size(), Sn.rows()));
  int degenerate = 0;
  const TriangleTransforms motion = deformation_gradients(Tn.F, Tn.V, Te, &degenerate);
  Eigen::MatrixX3d out(Sn.rows(), 3);
  for (Eigen::Index i = 0; i < Sn.rows(); ++i) {
    const Eigen::Vector3d p = Sn.row(i).transpose();
    const SurfacePoint& s = closest[size_t(i)];
    // x ↦ Q (x − a_n) + a_e: on the triangle's plane the barycentric map,
    // off it the offset moves with the triangle's frame (degenerate T_n
    // triangles got the identity: the offset is kept as it is).
    const Eigen::Vector3d on_neutral = s.point, on_expression = point_on(Tn.F, Te, s);
    const Eigen::Vector3d follows = on_expression + motion[size_t(s.triangle)] * (p - on_neutral);
    const double d = (p - on_neutral).norm();
    if (!(d > reach)) {
      out.row(i) = follows.transpose();
      continue;
    }
    const double t = std::min((d - reach) / (2 * reach), 1.0), w = 1 - t * t * (3 - 2 * t);
    out.row(i) = (p + w * (follows - p)).transpose();
  }
  return out;
}

Eigen::MatrixX3d registered_expression(const MeshArrays& Tn, const Eigen::MatrixX3d& Te, const Eigen::MatrixX3d& Sn) {
  return registered_expression(Tn, Te, Sn, closest_on(Tn, Sn));
}

TransferredExpression extended_transfer(const DeformationTransfer& reference, const MeshArrays& S, const Eigen::MatrixX3d& Sn,
                                        const Eigen::MatrixX3d& Se) {
  if (Sn.rows() != S.V.rows() || Se.rows() != S.V.rows())
    throw std::invalid_argument(fmt::format("extended transfer: the registered shapes have {} and {} vertices, the reference {}",
                                            Sn.rows(), Se.rows(), S.V.rows()));
  TransferredExpression out;
  // A triangle NICP collapsed in S̃_n has no transform: the identity, counted.
  const TriangleTransforms q = deformation_gradients(S.F, Sn, Se, &out.identity_triangles);
  out.positions = place(reference.solve(q, pins_of(reference, S)), S.V, Sn, Se);
  return out;
}

TrianglePairs nearest_centroid_correspondence(const Eigen::MatrixX3i& F_ref, const Eigen::MatrixX3d& Sn, const MeshArrays& T) {
  const Eigen::MatrixX3d target_c = triangle_centroids(T.F, T.V), ref_c = triangle_centroids(F_ref, Sn);
  const Eigen::MatrixX3d target_n = triangle_normals(T.F, T.V), ref_n = triangle_normals(F_ref, Sn);
  using Tree = nanoflann::KDTreeEigenMatrixAdaptor<Eigen::MatrixX3d, 3, nanoflann::metric_L2_Simple>;
  Tree tree(3, std::cref(target_c), 16);
  tree.index->buildIndex();
  TrianglePairs out;
  out.reserve(size_t(F_ref.rows()));
  constexpr size_t k = 8;
  for (Eigen::Index t = 0; t < F_ref.rows(); ++t) {
    std::array<Eigen::Index, k> idx;
    std::array<double, k> d2;
    const Eigen::Vector3d p = ref_c.row(t).transpose();
    const size_t found = tree.index->knnSearch(p.data(), k, idx.data(), d2.data());
    const Eigen::Vector3d n = ref_n.row(t).transpose();
    int pick = int(idx[0]);  // nearest, unless a nearby one has a compatible normal
    for (size_t i = 0; i < found; ++i)
      if (target_n.row(idx[i]).dot(n) > 0) {
        pick = int(idx[i]);
        break;
      }
    out.emplace_back(int(t), pick);
  }
  return out;
}

Eigen::VectorXd correspondence_weights(const TrianglePairs& pairs, int reference_triangles) {
  Eigen::VectorXd w = Eigen::VectorXd::Zero(reference_triangles);
  for (const auto& [r, t] : pairs) {
    if (r < 0 || r >= reference_triangles)
      throw std::invalid_argument(fmt::format("correspondence: reference triangle {} is out of range (0..{})", r, reference_triangles - 1));
    w[r] += 1;
  }
  for (Eigen::Index j = 0; j < w.size(); ++j)
    if (w[j] == 0) w[j] = 1;
  return w;
}

TransferredExpression correspondence_transfer(const DeformationTransfer& reference, const MeshArrays& S, const MeshArrays& Tn,
                                              const Eigen::MatrixX3d& Te, const TrianglePairs& pairs, const Eigen::MatrixX3d& Sn,
                                              const Eigen::MatrixX3d& Se) {
  if (reference.triangles() != S.F.rows())
    throw std::invalid_argument("correspondence transfer: the solver is for another mesh than the reference");
  const TriangleTransforms q = deformation_gradients(Tn.F, Tn.V, Te);
  TriangleTransforms want(size_t(S.F.rows()), Eigen::Matrix3d::Zero());
  std::vector<int> count(size_t(S.F.rows()), 0);
  for (const auto& [r, t] : pairs) {
    if (r < 0 || r >= S.F.rows() || t < 0 || t >= Tn.F.rows())
      throw std::invalid_argument(fmt::format("correspondence transfer: pair ({}, {}) is out of range", r, t));
    want[size_t(r)] += q[size_t(t)], ++count[size_t(r)];
  }
  TransferredExpression out;
  for (size_t j = 0; j < want.size(); ++j)
    if (count[j]) want[j] /= count[j];
    else want[j].setIdentity(), ++out.identity_triangles;
  out.positions = place(reference.solve(want, pins_of(reference, S)), S.V, Sn, Se);
  return out;
}

ExpressionScheme expression_scheme(const std::string& name) {
  if (name == "extended") return ExpressionScheme::extended;
  if (name == "original") return ExpressionScheme::original;
  if (name == "nearest_centroid") return ExpressionScheme::nearest_centroid;
  throw std::invalid_argument(fmt::format("expression transfer: scheme '{}' is none of extended, original, nearest_centroid", name));
}

namespace {

Eigen::MatrixX3d registered_or_register(const MeshArrays& S, const MeshArrays& Tn, const std::vector<std::pair<int, int>>& markers,
                                        Eigen::MatrixX3d given, std::optional<RegistrationReport>& report) {
  if (given.size()) {
    if (given.rows() != S.V.rows())
      throw std::invalid_argument(fmt::format("expression transfer: the registered neutral has {} vertices, the reference {}", given.rows(),
                                              S.V.rows()));
    return given;
  }
  Registration r = register_nonrigid(S.F, S.V, Tn.F, Tn.V, markers);
  report = r.report;
  return std::move(r.positions);
}

TrianglePairs pairs_for(ExpressionScheme scheme, const MeshArrays& S, const MeshArrays& Tn, const Eigen::MatrixX3d& Sn,
                        const std::vector<std::pair<int, int>>& markers) {
  if (scheme == ExpressionScheme::extended) return {};
  if (scheme == ExpressionScheme::nearest_centroid) return nearest_centroid_correspondence(S.F, Sn, Tn);
  // Sumner's correspondence deforms the transforms' source (T_n) onto the
  // reference; its pairs come back as (target, reference).
  std::vector<std::pair<int, int>> target_to_reference;
  for (auto [r, t] : markers) target_to_reference.emplace_back(t, r);
  TrianglePairs pairs;
  for (auto [t, r] : sumner_correspondence(Tn.F, Tn.V, S.F, S.V, target_to_reference).pairs) pairs.emplace_back(r, t);
  return pairs;
}

}  // namespace

ExpressionTransfer::ExpressionTransfer(MeshArrays reference, MeshArrays target_neutral, ExpressionScheme scheme,
                                       const std::vector<std::pair<int, int>>& markers, Eigen::MatrixX3d registered_neutral)
    : reference_(std::move(reference)),
      target_neutral_(std::move(target_neutral)),
      scheme_(scheme),
      registered_neutral_(registered_or_register(reference_, target_neutral_, markers, std::move(registered_neutral), report_)),
      closest_(closest_on(target_neutral_, registered_neutral_)),
      pairs_(pairs_for(scheme, reference_, target_neutral_, registered_neutral_, markers)),
      solver_(reference_.F, reference_.V, {},
              scheme == ExpressionScheme::extended ? Eigen::VectorXd() : correspondence_weights(pairs_, int(reference_.F.rows()))) {}

TransferredExpression ExpressionTransfer::transfer(const Eigen::MatrixX3d& Te) const {
  // Registered vertices farther than a tenth of the target's size from it
  // (the back of a whole head, a neck) follow its motion less and less, and
  // not at all beyond three tenths. Measured on the procedural face closed
  // into a head, given a wide jaw: without the fade 3 % of its triangles
  // flipped and vertices moved up to 1.5 times the face's size; with it 0.2 %
  // and 0.46 (the face alone: 0.46). Vertices closer follow fully: the
  // demo's float 0.28 cm at most, MediaPipe's past a procedural face 2.1 cm,
  // of a 25 cm target.
  const double reach = 0.1 * (target_neutral_.V.colwise().maxCoeff() - target_neutral_.V.colwise().minCoeff()).norm();
  const Eigen::MatrixX3d Se = registered_expression(target_neutral_, Te, registered_neutral_, closest_, reach);
  if (scheme_ == ExpressionScheme::extended) return extended_transfer(solver_, reference_, registered_neutral_, Se);
  return correspondence_transfer(solver_, reference_, target_neutral_, Te, pairs_, registered_neutral_, Se);
}

}  // namespace furrow
