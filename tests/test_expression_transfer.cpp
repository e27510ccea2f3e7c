// Expression transfer between procedural faces of different resolution and
// identity (paper Fig. 5): the reference takes on the target's expression;
// the reference performing the same expression weights is the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "face_arrays.h"
#include "nodes/face_model/face_model.h"
#include "nodes/face_model/procedural_face.h"
#include "nodes/transfer/expression_transfer.h"

using namespace furrow;

namespace {

MeshArrays arrays_of(const TriMesh& m, const Eigen::VectorXd& stacked) { return {furrow::testing::faces_of(m), furrow::testing::rows_of(stacked)}; }

struct Outcome {
  double extended, extended_registered, original, registration_only;  // RMS error relative to the true expression's RMS displacement
};

// `scan_noise`: Gaussian noise (cm, per coordinate) on every vertex of the
// target's neutral and expression, independently, as a captured scan has.
Outcome transfer_between(int reference_rows, int target_rows, double scan_noise = 0) {
  const FaceModel ref = make_procedural_face({reference_rows}), tgt = make_procedural_face({target_rows});
  Eigen::VectorXd w_id = Eigen::VectorXd::Zero(tgt.n_identity_modes());
  for (Eigen::Index k = 0; k < w_id.size(); ++k) w_id[k] = 0.7 * std::cos(1.3 * double(k));
  const Eigen::VectorXd w_exp = expression_weights(ref, {"jawOpen=0.6", "mouthSmile_L=0.8", "mouthSmile_R=0.8", "browInnerUp_L=1", "browInnerUp_R=1"});
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(ref.n_identity_modes());
  const MeshArrays S = arrays_of(ref.neutral, identity_face(ref, zero));
  const Eigen::MatrixX3d truth = arrays_of(ref.neutral, expression_face(ref, zero, w_exp)).V;
  MeshArrays Tn = arrays_of(tgt.neutral, identity_face(tgt, w_id));
  Eigen::MatrixX3d Te = arrays_of(tgt.neutral, expression_face(tgt, w_id, w_exp)).V;
  if (scan_noise > 0) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0, scan_noise);
    for (Eigen::Index i = 0; i < Te.size(); ++i) Tn.V.data()[i] += noise(rng), Te.data()[i] += noise(rng);
  }
  std::vector<std::pair<int, int>> markers;
  for (size_t k = 0; k < ref.landmarks.size(); ++k) markers.push_back({ref.landmarks[k], tgt.landmarks[k]});

  const Registration rn = register_nonrigid(S.F, S.V, Tn.F, Tn.V, markers);
  const Registration re = register_nonrigid(S.F, S.V, Tn.F, Te, markers);
  const DeformationTransfer dt(S.F, S.V);
  // S̃_e two ways: registered afresh (the paper), or S̃_n's surface points
  // carried onto T_e (the target's expressions share its mesh).
  const Eigen::MatrixX3d carried = carry_surface_points(Tn.F, Tn.V, rn.positions, Te);
  const Eigen::MatrixX3d ext = extended_transfer(dt, S, rn.positions, carried);
  const Eigen::MatrixX3d ext_registered = extended_transfer(dt, S, rn.positions, re.positions);
  const auto corr = triangle_correspondence(S.F, rn.positions, Tn);
  const Eigen::MatrixX3d orig = original_transfer(dt, S, Tn, Te, corr, rn.positions, re.positions);
  const double scale = std::sqrt((truth - S.V).rowwise().squaredNorm().mean());
  auto err = [&](const Eigen::MatrixX3d& x) { return std::sqrt((x - truth).rowwise().squaredNorm().mean()) / scale; };
  // Without deformation transfer (Fig. 6): the registered expression itself,
  // which has the target's identity, not the reference's.
  const Outcome o{err(ext), err(ext_registered), err(orig), err(re.positions)};
  std::printf("reference %d rows, target %d rows, scan noise %.3f cm: relative RMS error extended %.3f (S~e registered: %.3f), "
              "original %.3f, registration only %.3f\n",
              reference_rows, target_rows, scan_noise, o.extended, o.extended_registered, o.original, o.registration_only);
  return o;
}

}  // namespace

// Measured (relative RMS error against the reference's true expression):
//   reference 60 rows, target 60:  extended 0.036, original 0.065, registration only 0.43
//   reference 40 rows, target 110: extended 0.105, original 0.083, registration only 0.52
//   reference 30 rows, target 150: extended 0.136, original 0.133, registration only 0.49
// (S̃_e registered afresh instead of carried: 0.24-0.27.) On these smooth,
// noiseless faces the paper's advantage for much denser targets does not
// show: a small target triangle samples a smooth deformation well (with
// scan noise it does: the next test). Both schemes
// must beat using the registration alone (Fig. 6), by far.
TEST(ExpressionTransfer, BothSchemesRecoverTheExpressionAcrossTopologies) {
  const Outcome same = transfer_between(60, 60);
  EXPECT_LT(same.extended, 0.08);
  EXPECT_LT(same.extended, same.original);
  EXPECT_LT(same.extended, same.extended_registered);
  const Outcome dense = transfer_between(40, 110);
  EXPECT_LT(dense.extended, 0.2);
  EXPECT_LT(dense.original, 0.2);
  EXPECT_LT(dense.extended, 0.4 * dense.registration_only);
  EXPECT_LT(dense.original, 0.4 * dense.registration_only);
}

// Where the paper's advantage does show: a much denser target with scan
// noise. Sumner's scheme gives each reference triangle one small target
// triangle's transform, noise and all; the extended scheme carries the
// target's surface at the reference's own, larger, triangles. Measured,
// 40 -> 110 rows: noise 0.1 mm extended 0.107 vs original 0.155; 0.2 mm
// 0.119 vs 0.285 (no noise: 0.105 vs 0.083).
TEST(ExpressionTransfer, ExtendedBeatsOriginalOnANoisyDenseTarget) {
  const Outcome noisy = transfer_between(40, 110, 0.01);
  EXPECT_LT(noisy.extended, 0.15);
  EXPECT_LT(noisy.extended, 0.8 * noisy.original);
}
