#include "base/geometry/piece_motion.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "base/geometry/mesh_pieces.h"
#include "base/geometry/similarity.h"

namespace furrow {

PieceAnchors anchor_pieces(const Eigen::MatrixX3d& face_rest, const Eigen::MatrixX3i& pieces_F, const Eigen::MatrixX3d& pieces_V) {
  if (face_rest.rows() < 3) throw std::invalid_argument("anchor_pieces: the face has fewer than 3 vertices");
  PieceAnchors a;
  if (pieces_V.rows() == 0) return a;
  a.piece_vertices = mesh_pieces(pieces_F, pieces_V).vertices;
  for (const std::vector<int>& piece : a.piece_vertices) {
    // Each piece vertex's nearest face vertex: the lower teeth take the
    // lower lip's side, the upper teeth the upper lip's.
    std::vector<int> anchors;
    for (int v : piece) {
      Eigen::Index nearest = 0;
      (face_rest.rowwise() - pieces_V.row(v)).rowwise().squaredNorm().minCoeff(&nearest);
      anchors.push_back(int(nearest));
    }
    std::sort(anchors.begin(), anchors.end());
    anchors.erase(std::unique(anchors.begin(), anchors.end()), anchors.end());
    if (anchors.size() < size_t(kMinPieceAnchors)) {
      // Too few to hold a rotation well (a small piece): the face vertices
      // nearest to its centre as well.
      Eigen::RowVector3d centre = Eigen::RowVector3d::Zero();
      for (int v : piece) centre += pieces_V.row(v);
      centre /= double(piece.size());
      std::vector<std::pair<double, int>> by_distance(size_t(face_rest.rows()));
      for (Eigen::Index f = 0; f < face_rest.rows(); ++f) by_distance[size_t(f)] = {(face_rest.row(f) - centre).squaredNorm(), int(f)};
      const size_t least = std::min(by_distance.size(), size_t(kMinPieceAnchors));
      std::partial_sort(by_distance.begin(), by_distance.begin() + Eigen::Index(least), by_distance.end());
      for (size_t i = 0; i < least; ++i) anchors.push_back(by_distance[i].second);
      std::sort(anchors.begin(), anchors.end());
      anchors.erase(std::unique(anchors.begin(), anchors.end()), anchors.end());
    }
    a.anchors.push_back(std::move(anchors));
  }
  return a;
}

namespace {

// The rigid motion of the anchors' best-agreeing half (least trimmed
// squares by concentration steps: fit, keep the half that the fit moves
// best, fit again, until that half is the same): a socket's lids move
// over the eyeball while the rest of its rim stays, and the eyeball goes
// with the rest, not down with the lids. Anchors that all move rigidly give
// the plain fit.
Similarity trimmed_rigid_motion(const Eigen::Matrix3Xd& from, const Eigen::Matrix3Xd& to) {
  Similarity motion = umeyama(from, to, false);
  const Eigen::Index n = from.cols(), half = std::max<Eigen::Index>(3, (n + 1) / 2);
  if (n <= half) return motion;
  std::vector<Eigen::Index> order(static_cast<size_t>(n)), kept;
  for (int step = 0; step < kTrimSteps; ++step) {
    std::vector<double> residual(static_cast<size_t>(n));
    for (Eigen::Index i = 0; i < n; ++i) residual[size_t(i)] = (motion.apply(from.col(i)) - to.col(i)).squaredNorm();
    std::iota(order.begin(), order.end(), Eigen::Index(0));
    std::stable_sort(order.begin(), order.end(), [&](Eigen::Index a, Eigen::Index b) { return residual[size_t(a)] < residual[size_t(b)]; });
    std::vector<Eigen::Index> best(order.begin(), order.begin() + half);
    std::sort(best.begin(), best.end());
    if (best == kept) break;
    kept = std::move(best);
    Eigen::Matrix3Xd f(3, half), t(3, half);
    for (Eigen::Index i = 0; i < half; ++i) f.col(i) = from.col(kept[size_t(i)]), t.col(i) = to.col(kept[size_t(i)]);
    motion = umeyama(f, t, false);
  }
  return motion;
}

}  // namespace

Eigen::MatrixX3d carry_pieces(const PieceAnchors& a, const Eigen::MatrixX3d& face_rest, const Eigen::MatrixX3d& face_frame,
                              const Eigen::MatrixX3d& pieces_rest) {
  if (face_frame.rows() != face_rest.rows())
    throw std::invalid_argument("carry_pieces: the frame has " + std::to_string(face_frame.rows()) + " face vertices, the rest " +
                                std::to_string(face_rest.rows()));
  Eigen::MatrixX3d out = pieces_rest;
  for (size_t k = 0; k < a.piece_vertices.size(); ++k) {
    const std::vector<int>& anchors = a.anchors[k];
    Eigen::Matrix3Xd from(3, Eigen::Index(anchors.size())), to(3, Eigen::Index(anchors.size()));
    for (size_t i = 0; i < anchors.size(); ++i)
      from.col(Eigen::Index(i)) = face_rest.row(anchors[i]).transpose(), to.col(Eigen::Index(i)) = face_frame.row(anchors[i]).transpose();
    const Similarity motion = trimmed_rigid_motion(from, to);
    for (int v : a.piece_vertices[k]) out.row(v) = motion.apply(pieces_rest.row(v).transpose()).transpose();
  }
  return out;
}

}  // namespace furrow
