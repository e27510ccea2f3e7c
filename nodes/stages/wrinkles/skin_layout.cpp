#include "nodes/stages/wrinkles/skin_layout.h"

#include <algorithm>
#include <cmath>

#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/face_model/face_regions.h"

namespace furrow {

const std::map<std::string, double>& region_depth_calibration() {
  static const std::map<std::string, double> scale = {{"glabella", 0.5}};
  return scale;
}

SkinLayout skin_layout(const FaceModel& model) {
  SkinLayout layout;
  if (model.landmarks.size() < 68) return layout;
  for (size_t i = 0; i < 68; ++i)
    if (model.landmarks[i] < 0) return layout;
  layout.pattern = positions_of(model.neutral);
  const FaceRegions regions = face_regions(layout.pattern, model.landmarks);
  const Eigen::Index nv = layout.pattern.rows();
  layout.origin = regions.origin;
  layout.depth_scale = Eigen::VectorXd::Ones(nv);
  for (const auto& [name, scale] : region_depth_calibration()) {
    const int r = regions.index(name);
    if (r >= 0) layout.depth_scale += (scale - 1) * regions.weights.col(r);
  }
  // The crease's half-width: about 1.6 mm on an adult face.
  constexpr double kCreaseSigma = 0.025;
  layout.side.resize(nv);
  layout.fold_zone.resize(nv);
  layout.fold_profile.resize(nv);
  // The fold zone reaches further than the nasolabial region (0.12 IOD):
  // a smile compresses the whole cheek beside the fold, and real skin there
  // gathers into the one crease rather than rippling (the ripples a smile
  // made before were 5-6 parallel lines where a real smile shows one).
  auto smooth01 = [](double t) {
    t = std::clamp(t, 0.0, 1.0);
    return t * t * (3 - 2 * t);
  };
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Eigen::Vector2d q = regions.frame.row(v).transpose();
    layout.side[v] = std::clamp(q.x() / 0.5, -1.0, 1.0);
    const double dist = std::min(distance_to_segment(q, regions.nasolabial[0]), distance_to_segment(q, regions.nasolabial[1]));
    layout.fold_zone[v] = smooth01((0.34 - dist) / 0.12);
    layout.fold_profile[v] = std::exp(-0.5 * (dist / kCreaseSigma) * (dist / kCreaseSigma));
  }
  return layout;
}

}  // namespace furrow
