// Expression transfer between procedural faces of different resolution and
// identity (paper Fig. 5): the reference takes on the target's expression;
// the reference performing the same expression weights is the truth.
#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <random>

#include "face_arrays.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "base/geometry/surface_locator.h"
#include "nodes/stages/transfer/deformation_check.h"
#include "nodes/stages/transfer/expression_transfer.h"
#include "nodes/stages/transfer/sumner_correspondence.h"
#include "base/geometry/mesh_arrays.h"
#include "graph/api/types/metrics.h"
#include "nodes/values/mesh.h"
#include "test_support.h"

using namespace furrow;

namespace {

MeshArrays arrays_of(const TriMesh& m, const Eigen::MatrixX3d& V) { return {furrow::testing::faces_of(m), V}; }

double rms(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) { return std::sqrt((a - b).rowwise().squaredNorm().mean()); }

struct Faces {
  MeshArrays S, Tn;                   // reference neutral, target neutral
  Eigen::MatrixX3d truth, Te;         // the reference's true expression, the target's expression
  std::vector<std::pair<int, int>> markers;  // (reference vertex, target vertex)
};

// `scan_noise`: Gaussian noise (cm, per coordinate) on every vertex of the
// target's neutral and expression, independently, as a captured scan has.
Faces faces(int reference_rows, int target_rows, double scan_noise = 0) {
  const FaceModel ref = make_procedural_face({reference_rows}), tgt = make_procedural_face({target_rows});
  Eigen::VectorXd w_id = Eigen::VectorXd::Zero(tgt.n_identity_modes());
  for (Eigen::Index k = 0; k < w_id.size(); ++k) w_id[k] = 0.7 * std::cos(1.3 * double(k));
  const Eigen::VectorXd w_exp = expression_weights(ref, {"jawOpen=0.6", "mouthSmile_L=0.8", "mouthSmile_R=0.8", "browInnerUp_L=1", "browInnerUp_R=1"});
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(ref.n_identity_modes());
  Faces f;
  f.S = arrays_of(ref.neutral, identity_face(ref, zero));
  f.truth = arrays_of(ref.neutral, expression_face(ref, zero, w_exp)).V;
  f.Tn = arrays_of(tgt.neutral, identity_face(tgt, w_id));
  f.Te = arrays_of(tgt.neutral, expression_face(tgt, w_id, w_exp)).V;
  if (scan_noise > 0) {
    std::mt19937_64 rng(11);
    std::normal_distribution<double> noise(0, scan_noise);
    for (Eigen::Index i = 0; i < f.Te.size(); ++i) f.Tn.V.data()[i] += noise(rng), f.Te.data()[i] += noise(rng);
  }
  for (size_t k = 0; k < ref.landmarks.size(); ++k) f.markers.push_back({ref.landmarks[k], tgt.landmarks[k]});
  return f;
}

std::vector<std::pair<int, int>> swapped(const std::vector<std::pair<int, int>>& pairs) {
  std::vector<std::pair<int, int>> out;
  for (auto [a, b] : pairs) out.emplace_back(b, a);
  return out;
}

// The three schemes (and registration alone, Fig. 6) on one pair of faces.
struct Outcome {
  Eigen::MatrixX3d extended, original, nearest_centroid, registration_only;
  int extended_identity = 0, original_identity = 0;
};

Outcome transfer(const Faces& f) {
  const Registration rn = register_nonrigid(f.S.F, f.S.V, f.Tn.F, f.Tn.V, f.markers);
  const Eigen::MatrixX3d Se = registered_expression(f.Tn, f.Te, rn.positions);
  Outcome o;
  const DeformationTransfer dt(f.S.F, f.S.V);
  const TransferredExpression ext = extended_transfer(dt, f.S, rn.positions, Se);
  o.extended = ext.positions, o.extended_identity = ext.identity_triangles;
  TrianglePairs sumner;
  for (auto [t, r] : sumner_correspondence(f.Tn.F, f.Tn.V, f.S.F, f.S.V, swapped(f.markers)).pairs) sumner.emplace_back(r, t);
  const DeformationTransfer dt_sumner(f.S.F, f.S.V, {}, correspondence_weights(sumner, int(f.S.F.rows())));
  const TransferredExpression orig = correspondence_transfer(dt_sumner, f.S, f.Tn, f.Te, sumner, rn.positions, Se);
  o.original = orig.positions, o.original_identity = orig.identity_triangles;
  const TrianglePairs nearest = nearest_centroid_correspondence(f.S.F, rn.positions, f.Tn);
  const DeformationTransfer dt_nearest(f.S.F, f.S.V, {}, correspondence_weights(nearest, int(f.S.F.rows())));
  o.nearest_centroid = correspondence_transfer(dt_nearest, f.S, f.Tn, f.Te, nearest, rn.positions, Se).positions;
  o.registration_only = register_nonrigid(f.S.F, f.S.V, f.Tn.F, f.Te, f.markers).positions;
  return o;
}

// Relative RMS error against the truth (over the truth's RMS displacement).
struct Errors {
  double extended, original, nearest_centroid, registration_only;
};

Errors errors(int reference_rows, int target_rows, double scan_noise = 0) {
  const Faces f = faces(reference_rows, target_rows, scan_noise);
  const Outcome o = transfer(f);
  const double scale = rms(f.truth, f.S.V);
  const Errors e{rms(o.extended, f.truth) / scale, rms(o.original, f.truth) / scale, rms(o.nearest_centroid, f.truth) / scale,
                 rms(o.registration_only, f.truth) / scale};
  std::printf("reference %d rows, target %d rows, scan noise %.3f cm: relative RMS error extended %.3f, original (Sumner) %.3f, "
              "nearest centroid %.3f, registration only %.3f; identity triangles extended %d, original %d\n",
              reference_rows, target_rows, scan_noise, e.extended, e.original, e.nearest_centroid, e.registration_only,
              o.extended_identity, o.original_identity);
  return e;
}

}  // namespace

// With no expression (T_e = T_n) nothing may move: S̃_n and S̃_e are one set
// of points, so every transform is the identity. (Before, S̃_e was S̃_n's
// points snapped onto T_n while S̃_n floated off it past the target's
// border, and that snap arrived in S_e as if it were expression.)
TEST(ExpressionTransfer, NoExpressionLeavesTheReferenceWhereItIs) {
  for (auto [reference_rows, target_rows] : {std::pair{60, 40}, std::pair{40, 110}}) {
    Faces f = faces(reference_rows, target_rows);
    f.Te = f.Tn.V;
    const Outcome o = transfer(f);
    EXPECT_LT(rms(o.extended, f.S.V), 1e-4) << reference_rows << " -> " << target_rows;  // cm
    EXPECT_LT(rms(o.original, f.S.V), 1e-4) << reference_rows << " -> " << target_rows;
    EXPECT_LT(rms(o.nearest_centroid, f.S.V), 1e-4) << reference_rows << " -> " << target_rows;
  }
}

// S̃_e carries S̃_n with the target's own triangle motion: points on T_n land
// on the same surface points of T_e, and a point off the surface keeps its
// offset through the triangle's affine map (here a rigid motion, so the
// distance to the surface is kept exactly).
TEST(ExpressionTransfer, RegisteredExpressionCarriesPointsOnAndOffTheSurface) {
  MeshArrays T;
  T.F.resize(2, 3), T.V.resize(4, 3);
  T.F << 0, 1, 2, 0, 2, 3;
  T.V << 0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::RowVector3d shift(0.3, -2, 5);
  const Eigen::MatrixX3d Te = (T.V * R.transpose()).rowwise() + shift;
  Eigen::MatrixX3d points(3, 3);
  points << 0.25, 0.5, 0,  // on the square
      0.5, 0.5, 0.2,       // above it
      1.5, 0.5, 0;         // beyond its border
  const Eigen::MatrixX3d carried = registered_expression(T, Te, points);
  const Eigen::MatrixX3d want = (points * R.transpose()).rowwise() + shift;
  EXPECT_LT(rms(carried, want), 1e-12) << carried;
  EXPECT_LT(rms(registered_expression(T, T.V, points), points), 1e-15);
}

// Sumner's correspondence pairs triangles from both sides: on a coarse and a
// dense face every triangle of each is in a pair, and the coarse face's
// triangles each pair with several dense ones (many-to-many).
TEST(ExpressionTransfer, SumnerCorrespondencePairsBothSidesManyToMany) {
  const Faces f = faces(30, 70);
  const SumnerCorrespondence c = sumner_correspondence(f.Tn.F, f.Tn.V, f.S.F, f.S.V, swapped(f.markers));
  // Unpaired: a few dense triangles along the border, past the coarse face.
  EXPECT_LT(c.unpaired_source, 0.01 * double(f.Tn.F.rows()));
  EXPECT_EQ(c.unpaired_target, 0);
  std::map<int, int> per_coarse;
  for (auto [dense, coarse] : c.pairs) ++per_coarse[coarse];
  EXPECT_EQ(per_coarse.size(), size_t(f.S.F.rows()));
  double mean = 0;
  for (auto [t, n] : per_coarse) mean += n;
  mean /= double(per_coarse.size());
  EXPECT_GT(mean, 2.5) << "dense triangles per coarse one";  // 70² / 30² ≈ 5.4 by area
  // Step 1 put the dense face onto the coarse one (away from its border).
  const SurfaceLocator coarse(f.S.F, f.S.V);
  double sum = 0;
  int inside = 0;
  for (Eigen::Index v = 0; v < c.deformed_source.rows(); ++v) {
    const SurfacePoint p = coarse.closest(c.deformed_source.row(v).transpose());
    if (p.beyond_border) continue;
    sum += (p.point - c.deformed_source.row(v).transpose()).squaredNorm(), ++inside;
  }
  EXPECT_GT(inside, 0.8 * double(c.deformed_source.rows()));
  EXPECT_LT(std::sqrt(sum / inside), 0.02);  // cm, on a face 16 cm wide
}

// Fig. 5, measured (relative RMS error against the reference's true
// expression; Sumner's correspondence as his paper builds it):
//   reference 60 rows, target 60:  extended 0.033, original 0.039, nearest centroid 0.039, registration only 0.41
//   reference 60 rows, target 40:  extended 0.136, original 0.172, nearest centroid 0.138, registration only 0.43
//   reference 40 rows, target 110: extended 0.093, original 0.159, nearest centroid 0.054, registration only 0.52
//   the same, 0.1 mm scan noise:  extended 0.095, original 0.162, nearest centroid 0.147
//   the same, 0.2 mm scan noise:  extended 0.110, original 0.167, nearest centroid 0.292
// Since the face's outline, eyes and mouth are smooth curves (issue 31),
// 40 -> 110 rows: extended 0.148, original 0.244, nearest centroid 0.111;
// with 0.1 mm noise 0.145, 0.238, 0.158 (60 -> 60: 0.034, 0.039, 0.039;
// 60 -> 40: 0.100, 0.226, 0.119). Not from the new lids and lips (0.148
// without them) nor from thin triangles at the smoothed border (0.163 when
// fewer vertices reach the curve); not found yet.
// The extended scheme beats Sumner's everywhere, most on the denser target
// (the paper's finding): Sumner's correspondence comes from his own
// deformation of the target onto the reference, which slides tangentially
// where only smoothness and the pull to identity hold it, and each
// reference triangle then averages the transforms of target triangles a
// little off. The nearest_centroid baseline wins on the noiseless denser
// target: one small target triangle, found through the NICP registration,
// samples a smooth deformation well; with scan noise it brings the noise
// along. Registration alone (Fig. 6) keeps the target's identity: far worse.
TEST(ExpressionTransfer, ExtendedBeatsSumnersAtEqualCoarserAndDenserResolution) {
  for (auto [reference_rows, target_rows] : {std::pair{60, 60}, std::pair{60, 40}, std::pair{40, 110}}) {
    const Errors e = errors(reference_rows, target_rows);
    EXPECT_LE(e.extended, e.original) << reference_rows << " -> " << target_rows;
    EXPECT_LT(e.extended, 0.4 * e.registration_only) << reference_rows << " -> " << target_rows;
    EXPECT_LT(e.original, 0.5 * e.registration_only) << reference_rows << " -> " << target_rows;
    if (reference_rows == target_rows) EXPECT_LT(e.extended, 0.07);
  }
}

// Scan noise on the dense target: the extended scheme keeps its accuracy
// (within 10%), the nearest-centroid baseline brings the noise along (20%
// worse or more) and ends no better than it, Sumner's stays behind.
TEST(ExpressionTransfer, ExtendedKeepsItsAccuracyOnANoisyDenseTarget) {
  const Errors clean = errors(40, 110), e = errors(40, 110, 0.01);
  EXPECT_LT(e.extended, 0.2);
  EXPECT_LT(e.extended, 1.1 * clean.extended);
  EXPECT_GT(e.nearest_centroid, 1.2 * clean.nearest_centroid);
  EXPECT_LE(e.extended, e.nearest_centroid);
  EXPECT_LT(e.extended, 0.8 * e.original);
}

// The plausibility check on Eq. 11's results: the reference given real
// expressions of another face (a wide jaw, a smile, a brow raise, all at
// once) passes without a warning; the same face crushed into a shell a third
// its size, mirrored (its triangles turned inside out) or thrown 30 % of its size
// fails, each naming what is wrong.
TEST(DeformationCheck, RealExpressionsPassAndCrushedMirroredOrThrownFacesFail) {
  const FaceModel ref = make_procedural_face({60}), tgt = make_procedural_face({44});
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(ref.n_identity_modes());
  Eigen::VectorXd w_id = Eigen::VectorXd::Zero(tgt.n_identity_modes());
  for (Eigen::Index k = 0; k < w_id.size(); ++k) w_id[k] = 0.7 * std::cos(1.3 * double(k));
  const MeshArrays S = arrays_of(ref.neutral, identity_face(ref, zero)), Tn = arrays_of(tgt.neutral, identity_face(tgt, w_id));
  std::vector<std::pair<int, int>> markers;
  for (size_t k = 0; k < ref.landmarks.size(); ++k) markers.push_back({ref.landmarks[k], tgt.landmarks[k]});
  const ExpressionTransfer et(S, Tn, ExpressionScheme::extended, markers);
  const DeformationLimits limits;
  for (const std::vector<std::string> e : {std::vector<std::string>{"jawOpen=1"}, {"mouthSmile_L", "mouthSmile_R"},
                                          {"browInnerUp_L", "browInnerUp_R", "browOuterUp_L", "browOuterUp_R"},
                                          {"jawOpen=0.8", "mouthPucker", "eyeBlink_L", "browDown_R"}}) {
    const Eigen::MatrixX3d Te = expression_face(tgt, w_id, expression_weights(tgt, e));
    const Eigen::MatrixX3d Se = et.transfer(Te).positions;
    const DeformationCheck driving = check_deformation(Tn.F, Tn.V, Te), c = check_deformation(S.F, S.V, Se);
    const DeformationVerdict v = judge(c, limits, driving);
    std::printf("%-12s flipped %.4f%%, max motion %.3f (driving %.3f), rms %.3f (%.3f), extent x %.3f y %.3f z %.3f\n", e[0].c_str(),
                100 * c.flipped, c.max_motion, driving.max_motion, c.rms_motion, driving.rms_motion, c.extent_after[0] / c.extent_before[0],
                c.extent_after[1] / c.extent_before[1], c.extent_after[2] / c.extent_before[2]);
    EXPECT_TRUE(v.message.empty()) << e[0] << ": " << v.message;
  }
  DeformationCheck still;  // a driving shape that hardly moves
  still.max_motion = 0.02;
  // A shell a third the size, centred where the face was.
  const Eigen::RowVector3d centre = S.V.colwise().mean();
  const Eigen::MatrixX3d crushed = ((S.V.rowwise() - centre) / 3.0).rowwise() + centre;
  DeformationVerdict v = judge(check_deformation(S.F, S.V, crushed), limits, still);
  EXPECT_TRUE(v.fails);
  EXPECT_NE(v.message.find("the bounding box goes from"), std::string::npos) << v.message;
  // Mirrored left to right about its centre: the same face to the eye,
  // every triangle turned inside out (what an inverted winding does).
  Eigen::MatrixX3d mirrored = S.V;
  mirrored.col(0) = 2 * centre[0] - mirrored.col(0).array();
  v = judge(check_deformation(S.F, S.V, mirrored), limits, still);
  EXPECT_TRUE(v.fails);
  EXPECT_NE(v.message.find("of the triangles flip"), std::string::npos) << v.message;
  EXPECT_GT(check_deformation(S.F, S.V, mirrored).flipped, 0.8);  // all but the side walls, which face along x
  Eigen::MatrixX3d thrown = S.V;
  const double diagonal = check_deformation(S.F, S.V, S.V).extent_before.norm();
  for (Eigen::Index i = 0; i < thrown.rows(); ++i)
    if (thrown(i, 1) < centre[1]) thrown(i, 2) += 0.3 * diagonal;  // the lower face pushed far forward
  v = judge(check_deformation(S.F, S.V, thrown), limits, still);
  EXPECT_TRUE(v.fails);
  EXPECT_NE(v.message.find("vertices move up to"), std::string::npos) << v.message;
  EXPECT_THROW(check_deformation(S.F, S.V, S.V.topRows(3)), std::invalid_argument);
}

// Through the engine, the route a user's scan takes (lib/target_mesh), on
// the procedural face closed into a whole head (mesh.close_into_head:
// scalp, back of the head, under the jaw) given a donor's wide jaw by
// Eq. 11. Registered, the head's back floats far past the donor's face; it
// used to swing on the lever of the border triangles' turn (3 % of the
// triangles flipped, vertices moved 1.5 times the face's size, the neck
// torn). Now what floats past a tenth of the target's size fades out of the
// target's motion: the face region opens its jaw as the face alone does,
// the back of the head stays where it was, and the check passes silently.
TEST(DeformationCheck, Eq11GivesAWholeHeadTheFacesExpression) {
  test::load_all_nodes();
  test::TempDir d;
  const FaceModel face = make_procedural_face({40});
  std::string own;
  for (int k = 0; k < 68; ++k) own += (k ? ", " : "") + std::to_string(face.landmarks[size_t(k)]);
  auto graph = [&](const std::string& scan, const std::string& marks, const std::string& check) {
    return d.write(scan + "-" + check + ".yaml",
                   "nodes:\n"
                   "  model: {type: face.procedural, params: {rows: 40}}\n"
                   "  face: {type: face.instance, in: {model: model.model}}\n"
                   "  head: {type: mesh.close_into_head, in: {mesh: face.mesh}}\n"
                   "  scan_model: {type: face.from_mesh, in: {mesh: " + scan + ".mesh}, params: {landmarks: [" + marks + "]}}\n"
                   "  donor: {type: face.procedural, params: {rows: 44}}\n"
                   "  donor_neutral: {type: face.instance, in: {model: donor.model}}\n"
                   "  donor_jaw: {type: face.instance, in: {model: donor.model}, params: {expressions: [jawOpen=1]}}\n"
                   "  eq11: {type: transfer.expression, in: {reference: " + scan + ".mesh, target_neutral: donor_neutral.mesh,"
                   " target_expression: donor_jaw.mesh, reference_model: scan_model.model, target_model: donor.model},"
                   " params: {check: " + check + "}}\n");
  };
  auto said = [](const test::GraphRun& run) {
    for (const auto& w : run.reporter.node_warnings)
      if (w.find("S_e, the reference with this expression: ") != std::string::npos) return true;
    return false;
  };
  auto positions = [](test::GraphRun& run, const std::string& id, const std::string& port) {
    return positions_of(value_cast<Mesh>(run.value(id, port))->mesh);
  };
  test::GraphRun alone(graph("face", own, "fail"), d.path / "cache");
  ASSERT_EQ(alone.status("eq11"), NodeStatus::Computed) << alone.exec->results()[alone.index("eq11")].error;
  EXPECT_FALSE(said(alone));

  test::GraphRun head(graph("head", own, "fail"), d.path / "cache");
  ASSERT_EQ(head.status("eq11"), NodeStatus::Computed) << head.exec->results()[head.index("eq11")].error;
  EXPECT_FALSE(said(head));
  const Eigen::MatrixX3d before = positions(head, "head", "mesh"), after = positions(head, "eq11", "expression");
  const Eigen::MatrixX3d face_alone = positions(alone, "eq11", "expression");
  const Eigen::Index nf = face_alone.rows();
  const double face_rms = std::sqrt((after.topRows(nf) - face_alone).rowwise().squaredNorm().mean());
  const Eigen::VectorXd back_motion = (after - before).bottomRows(before.rows() - nf).rowwise().norm();
  std::printf("whole head: its face %.3f cm RMS from the face alone's; the rest moves %.3f cm on average, the back pole %.4f\n",
              face_rms, back_motion.mean(), back_motion[back_motion.size() - 1]);
  EXPECT_LT(face_rms, 0.2);                                // cm: the face region takes the expression as the face alone does
  EXPECT_LT(back_motion[back_motion.size() - 1], 0.05);    // cm: the back of the head stays
  EXPECT_LT(*value_cast<Metrics>(head.value("eq11", "metrics"))->find("dt_flipped"), 0.005);

  // check: off is quiet, as is a plausible result; the fail path itself is
  // DeformationCheck.RealExpressionsPassAndCrushedMirroredOrThrownFacesFail's.
  test::GraphRun quiet(graph("head", own, "off"), d.path / "cache");
  EXPECT_EQ(quiet.status("eq11"), NodeStatus::Computed);
  EXPECT_FALSE(said(quiet));
}
