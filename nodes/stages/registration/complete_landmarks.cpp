#include "nodes/stages/registration/complete_landmarks.h"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>

namespace furrow {
namespace {

int nearest_vertex(const Eigen::MatrixX3d& V, const Eigen::RowVector3d& p) {
  Eigen::Index nearest = 0;
  (V.rowwise() - p).rowwise().squaredNorm().minCoeff(&nearest);
  return int(nearest);
}

}  // namespace

UnmarkedAlignmentOptions inner_face_search(const std::vector<int>& reference_landmarks) {
  UnmarkedAlignmentOptions search;
  for (size_t k = kFirstInnerLandmark; k < reference_landmarks.size(); ++k)
    if (reference_landmarks[k] >= 0) search.focus.push_back(reference_landmarks[k]);
  return search;
}

LandmarkCompletion complete_landmarks(const Eigen::MatrixX3i& reference_F, const Eigen::MatrixX3d& reference_V,
                                      const std::vector<int>& reference_landmarks, const Eigen::MatrixX3i& F,
                                      const Eigen::MatrixX3d& V, const std::vector<int>& given,
                                      const std::vector<ReferenceArticulation>& articulations,
                                      const NonRigidIcpOptions& options) {
  if (given.size() != reference_landmarks.size())
    throw std::invalid_argument(fmt::format("complete_landmarks: {} landmarks given, the reference has {}", given.size(),
                                            reference_landmarks.size()));
  std::vector<std::pair<int, int>> pairs;
  for (size_t k = 0; k < given.size(); ++k) {
    if (given[k] >= V.rows()) throw std::invalid_argument(fmt::format("landmark {} is vertex {}, past the face's {}", k, given[k], V.rows()));
    if (given[k] >= 0 && reference_landmarks[k] >= 0) pairs.emplace_back(reference_landmarks[k], given[k]);
  }
  LandmarkCompletion out;
  out.landmarks = given;
  out.residual.assign(given.size(), 0.0);
  out.found.assign(given.size(), false);
  // Nothing missing (a model that has all its landmarks): nothing to register.
  bool missing = false;
  for (size_t k = 0; k < given.size(); ++k) missing = missing || (given[k] < 0 && reference_landmarks[k] >= 0);
  if (!missing) return out;
  out.registered = true;
  NonRigidIcpOptions icp = options;
  Eigen::MatrixX3d reference = reference_V;  // as bent by the articulations
  // Fewer cannot pin a face's pose and proportions (4 fix a similarity
  // only): the face is found without markers, and every landmark the
  // reference has is guessed from there, held loosely (a guess is off by a
  // few millimetres; NICP's surface term is what places it).
  const UnmarkedAlignmentOptions search = inner_face_search(reference_landmarks);
  std::optional<SurfaceLocator> locator;  // the face's, for the bending (built once, where there is any)
  if (!articulations.empty()) locator.emplace(F, V);
  if (pairs.size() < 5) {
    out.automatic = true;
    out.alignment = align_unmarked(reference_F, reference_V, F, V, search);
    if (out.alignment.fit < kLeastFaceFit)
      throw NoFaceFits(fmt::format(
          "complete_landmarks: no place on the mesh fits the reference face (fit {:.2f} at best, under {}, from {} "
          "starts): give at least 5 landmarks (e.g. the outer eye corners 36 and 45, the nose tip 30, the "
          "mouth corners 48 and 54)",
          out.alignment.fit, kLeastFaceFit, out.alignment.starts));
    if (locator) {
      ArticulatedReference bent = articulate_reference(reference_F, reference_V, articulations, F, V, *locator, out.alignment, search);
      reference = std::move(bent.positions);
      out.alignment = bent.alignment;
      out.articulation_weights = bent.weights;
    }
    pairs.clear();
    for (size_t k = 0; k < given.size(); ++k) {
      if (reference_landmarks[k] < 0) continue;
      int at = given[k];
      if (at < 0) at = nearest_vertex(V, out.alignment.transform.apply(reference.row(reference_landmarks[k]).transpose()).transpose());
      pairs.emplace_back(reference_landmarks[k], at);
    }
    icp.marker_weight = options.marker_weight * kGuessedMarkerWeight;
  } else if (locator) {
    // Given landmarks (5 clicked, say) pin the pose but not an open jaw or
    // closed eyes: the reference is bent as in the search, from the
    // similarity the given pairs make (ICT people with the jaw open and 5
    // given: the chin 4.4 cm off unbent).
    Eigen::Matrix3Xd from(3, Eigen::Index(pairs.size())), to(3, Eigen::Index(pairs.size()));
    for (size_t i = 0; i < pairs.size(); ++i)
      from.col(Eigen::Index(i)) = reference_V.row(pairs[i].first).transpose(), to.col(Eigen::Index(i)) = V.row(pairs[i].second).transpose();
    const UnmarkedAlignment placed = refine_unmarked(reference_F, reference_V, *locator, umeyama(from, to), search);
    if (placed.inner_fit >= 0) {
      ArticulatedReference bent = articulate_reference(reference_F, reference_V, articulations, F, V, *locator, placed, search);
      reference = std::move(bent.positions);
      out.articulation_weights = bent.weights;
    }
  }
  const Registration r = register_nonrigid(reference_F, reference, F, V, pairs, icp);
  out.registration = r.report;
  for (size_t k = 0; k < given.size(); ++k) {
    if (given[k] >= 0 || reference_landmarks[k] < 0) continue;
    const Eigen::RowVector3d p = r.positions.row(reference_landmarks[k]);
    out.landmarks[k] = nearest_vertex(V, p);
    out.residual[k] = (V.row(out.landmarks[k]) - p).norm();
    out.found[k] = true;
  }
  return out;
}

}  // namespace furrow
