// Non-rigid registration (nodes/registration) between procedural faces of
// different resolution, identity, units and pose: the procedural face is a
// height field over its UV square, so the same identity built at the
// source's resolution is the true correspondence.
#include <gtest/gtest.h>

#include <cmath>

#include "face_arrays.h"
#include "nodes/face_model/face_model.h"
#include "nodes/face_model/procedural_face.h"
#include "nodes/registration/nonrigid_icp.h"

using namespace furrow;
using furrow::testing::faces_of;

namespace {


double rms(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) { return std::sqrt((a - b).rowwise().squaredNorm().mean()); }

}  // namespace

TEST(Registration, ClosestPointOnATriangleCoversEveryRegion) {
  const Eigen::Vector3d a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);
  EXPECT_TRUE(closest_point_on_triangle({0.2, 0.2, 1}, a, b, c).isApprox(Eigen::Vector3d(0.2, 0.2, 0)));
  EXPECT_TRUE(closest_point_on_triangle({-1, -1, 0}, a, b, c).isApprox(a));
  EXPECT_TRUE(closest_point_on_triangle({2, -0.1, 0}, a, b, c).isApprox(b));
  EXPECT_TRUE(closest_point_on_triangle({0.5, -1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0, 0)));
  EXPECT_TRUE(closest_point_on_triangle({1, 1, 0}, a, b, c).isApprox(Eigen::Vector3d(0.5, 0.5, 0)));
}

TEST(Registration, AFaceRegistersOntoAnotherResolutionIdentityAndUnit) {
  const FaceModel coarse = make_procedural_face({50}), fine = make_procedural_face({90});
  Eigen::VectorXd w_target = Eigen::VectorXd::Zero(fine.n_identity_modes());
  for (Eigen::Index k = 0; k < w_target.size(); ++k) w_target[k] = 0.8 * std::sin(1.7 * double(k) + 0.3);
  // The target in millimetres, turned and moved.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  auto to_target_frame = [&](const Eigen::MatrixX3d& V) {
    Eigen::MatrixX3d out = (V * R.transpose()) * 10.0;
    return Eigen::MatrixX3d(out.rowwise() + Eigen::RowVector3d(40, -25, 300));
  };
  const Eigen::MatrixX3d source = positions_of(coarse.neutral);
  const Eigen::MatrixX3d target = to_target_frame(identity_face(fine, w_target));
  const Eigen::MatrixX3d truth = to_target_frame(identity_face(coarse, w_target));
  std::vector<std::pair<int, int>> markers;
  for (size_t k = 0; k < coarse.landmarks.size(); ++k) markers.push_back({coarse.landmarks[k], fine.landmarks[k]});

  const double before = rms(source, truth);  // nowhere near: other units and pose
  const Registration r = register_nonrigid(faces_of(coarse.neutral), source, faces_of(fine.neutral), target, markers);
  const double err = rms(r.positions, truth);
  std::printf("registration: true-correspondence RMS %.3f mm, surface RMS %.4f mm over all vertices (max %.3f; accepted only "
              "%.4f), markers %.3f mm, rejected %.3f (beyond the border %.3f), scale %.3f\n",
              err, r.report.surface_rms, r.report.surface_max, r.report.accepted_rms, r.report.marker_rms, r.report.rejected_fraction,
              r.report.beyond_border_fraction, r.report.scale);
  EXPECT_GT(before, 100);
  // Bounds (measured 1.33 mm; surface 0.25 mm over all vertices, 0.080 over
  // the accepted ones; markers 0.012 mm; 0.9% rejected, all past the
  // target's border). The true-correspondence error is mostly the markers':
  // a landmark is the nearest vertex, and the two grids' nearest vertices
  // lie up to half a cell (~2 mm) apart.
  EXPECT_LT(err, 2.0);                  // mm, on a face 160 mm wide
  EXPECT_LT(r.report.surface_rms, 0.4);
  EXPECT_LT(r.report.accepted_rms, 0.15);
  EXPECT_LT(r.report.marker_rms, 0.5);
  EXPECT_LT(r.report.rejected_fraction, 0.05);  // the face's border, where matches are rejected
  EXPECT_LE(r.report.beyond_border_fraction, r.report.rejected_fraction);
  EXPECT_LE(r.report.accepted_rms, r.report.surface_rms + 1e-12);  // all vertices include the floating ones
  EXPECT_NEAR(r.report.scale, 10, 1);
}

TEST(Registration, BadInputNamesTheMarkerOrTriangle) {
  const FaceModel m = make_procedural_face({30});
  const Eigen::MatrixX3i F = faces_of(m.neutral);
  const Eigen::MatrixX3d V = positions_of(m.neutral);
  std::vector<std::pair<int, int>> markers = {{0, 0}, {1, 1}, {2, 2}, {int(V.rows()), 3}};
  try {
    register_nonrigid(F, V, F, V, markers);
    FAIL() << "a marker out of range was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("marker 3"), std::string::npos) << e.what();
  }
  EXPECT_THROW(register_nonrigid(F, V, F, V, {{0, 0}, {1, 1}}), std::invalid_argument);
  Eigen::MatrixX3i bad = F;
  bad(5, 1) = -2;
  EXPECT_THROW(register_nonrigid(F, V, bad, V, {{0, 0}, {1, 1}, {2, 2}, {3, 3}}), std::invalid_argument);
}
