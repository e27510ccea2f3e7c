// Non-rigid registration (nodes/stages/registration) between procedural faces of
// different resolution, identity, units and pose: the procedural face is a
// height field over its UV square, so the same identity built at the
// source's resolution is the true correspondence.
#include <gtest/gtest.h>

#include <cmath>

#include "face_arrays.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/metrics.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "graph/api/types/matrix.h"
#include "nodes/values/face_model_value.h"
#include "nodes/values/mesh.h"
#include "nodes/stages/registration/nonrigid_icp.h"
#include "base/geometry/unit_ratio.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"
#include "test_support.h"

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
  EXPECT_LT(r.report.marker_misfit, 0.12);  // the same points on two people, whatever the units and pose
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
  // Markers on other points: landmarks paired in reverse order.
  std::vector<std::pair<int, int>> crossed;
  for (size_t k = 0; k < m.landmarks.size(); ++k) crossed.push_back({m.landmarks[k], m.landmarks[m.landmarks.size() - 1 - k]});
  try {
    register_nonrigid(F, V, F, V, crossed);
    FAIL() << "crossed markers were accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("the markers are not the same points"), std::string::npos) << e.what();
  }
  // A stray vertex (a hole's centre left in the file): named, with the fix,
  // where it used to be "the stiffness system could not be factorized".
  Eigen::MatrixX3d stray(V.rows() + 1, 3);
  stray << V, Eigen::RowVector3d(100, 0, 0);
  try {
    register_nonrigid(F, stray, F, V, {{0, 0}, {1, 1}, {2, 2}, {3, 3}});
    FAIL() << "a stray source vertex was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("1 of the source's vertices are in no triangle (the first: vertex " +
                                         std::to_string(V.rows()) + ")"),
              std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("drop_unreferenced"), std::string::npos) << e.what();
  }
}

// Scales the faces' sizes say: a fifth either way is two people; ten times,
// a target in mm against a source in cm; a tenth, the other way round.
TEST(UnitRatio, ReadsCommonChangesOfUnitsAndNothingElse) {
  EXPECT_EQ(unit_ratio(1.15).ratio, 1.0);
  EXPECT_EQ(unit_ratio(0.62).ratio, 1.0);
  EXPECT_TRUE(unit_ratio(1.15).reading.empty());
  EXPECT_EQ(unit_ratio(9.4).ratio, 10.0);
  EXPECT_EQ(unit_ratio(9.4).reading, "the target looks to be in millimetres where the source is in centimetres");
  EXPECT_DOUBLE_EQ(unit_ratio(0.104).ratio, 0.1);
  EXPECT_EQ(unit_ratio(0.104).reading, "the source looks to be in millimetres where the target is in centimetres");
  EXPECT_EQ(unit_ratio(0.0098).ratio, 0.01);
  EXPECT_DOUBLE_EQ(unit_ratio(103).ratio, 100.0);
  EXPECT_NE(unit_ratio(103).reading.find("the source looks to be in metres"), std::string::npos);
  // Near inches: units unknown (a face drawn at a scale of its own measures
  // anything), the inches mentioned, the scale itself kept.
  EXPECT_DOUBLE_EQ(unit_ratio(0.41).ratio, 0.41);
  EXPECT_FALSE(unit_ratio(0.41).known());
  EXPECT_EQ(unit_ratio(0.41).maybe, "the target in inches where the source is in centimetres");
  EXPECT_DOUBLE_EQ(unit_ratio(2.4).ratio, 2.4);
  EXPECT_EQ(unit_ratio(2.4).maybe, "the source in inches where the target is in centimetres");
  EXPECT_TRUE(unit_ratio(9.4).maybe.empty());
  EXPECT_EQ(unit_ratio(5).ratio, 5.0);  // no common unit: the scale itself, unnamed
  EXPECT_FALSE(unit_ratio(5).known());
}

// Units a user states: their ratio, and a measured scale checked against it.
TEST(UnitRatio, StatedUnitsAreCheckedAgainstTheMeasuredScale) {
  EXPECT_DOUBLE_EQ(stated_unit_ratio("cm", "mm"), 10.0);
  EXPECT_DOUBLE_EQ(stated_unit_ratio("mm", "m"), 0.001);
  EXPECT_DOUBLE_EQ(stated_unit_ratio("in", "cm"), 2.54);
  EXPECT_THROW(stated_unit_ratio("cm", "furlong"), std::invalid_argument);
  EXPECT_EQ(stated_units_disagree("cm", "mm", 9.1), "");   // a smaller person in mm
  EXPECT_EQ(stated_units_disagree("cm", "cm", 1.4), "");
  const std::string why = stated_units_disagree("cm", "cm", 9.6);  // said cm, measured mm
  EXPECT_NE(why.find("it looks like the target in mm"), std::string::npos) << why;
  EXPECT_NE(stated_units_disagree("cm", "m", 1.0).find("the target in cm"), std::string::npos);
  EXPECT_NE(stated_units_disagree("cm", "cm", 5).find("neither looks to be in a unit"), std::string::npos);
}

// The same face with brow-raise wrinkles in cm and in mm: mesh.register of
// the cm face onto the mm one reports units_scale 10 and warns which side
// is in which unit; mesh.subdivide given that scale refines the mm face
// exactly as the cm face with the same epsilon (in cm); without it, the mm
// face's ten-times-larger displacements refine far more.
TEST(UnitRatio, ARegistrationFindsMillimetresAndSubdivisionKeepsItsThresholdInCentimetres) {
  test::load_all_nodes();
  test::TempDir d;
  const FaceModel m = make_procedural_face({30});
  const Eigen::MatrixX3d neutral = positions_of(m.neutral);
  const Eigen::MatrixX3d raised =
      expression_face(m, {}, expression_weights(m, {"browInnerUp_L", "browInnerUp_R", "browOuterUp_L", "browOuterUp_R"}));
  WrinkleParams prm;
  prm.fine_detail = 0;
  const Eigen::VectorXd disp = strain_wrinkles(m.neutral, neutral, raised, prm);
  for (double unit : {1.0, 10.0}) {
    VertexScalars scalars;
    scalars["displacement"] = std::vector<double>(disp.data(), disp.data() + disp.size());
    for (double& x : scalars["displacement"]) x *= unit;
    write_mesh(d.path / (unit == 1 ? "cm.ply" : "mm.ply"), mesh_with_positions(m.neutral, raised * unit), scalars);
  }
  std::string marks;
  for (int l : m.landmarks) marks += (marks.empty() ? "" : ", ") + std::to_string(l);
  const auto g = d.write("g.yaml", "nodes:\n"
                                   "  cm: {type: mesh.load, params: {file: cm.ply}}\n"
                                   "  mm: {type: mesh.load, params: {file: mm.ply}}\n"
                                   "  reg: {type: mesh.register, in: {source: cm.mesh, target: mm.mesh}, params: {source_markers: [" + marks +
                                   "], target_markers: [" + marks + "]}}\n"
                                   "  sub_cm: {type: mesh.subdivide, in: {mesh: cm.mesh}, params: {property: displacement}}\n"
                                   "  sub_mm: {type: mesh.subdivide, in: {mesh: mm.mesh, units_scale: reg.units_scale}, params: {property: displacement}}\n"
                                   "  sub_mm_raw: {type: mesh.subdivide, in: {mesh: mm.mesh}, params: {property: displacement}}\n");
  test::GraphRun run(g, d.path / "cache");
  ASSERT_EQ(run.count(NodeStatus::Failed), 0u);
  EXPECT_EQ(value_cast<Scalar>(run.value("reg", "units_scale"))->value, 10.0);
  EXPECT_NEAR(*value_cast<Metrics>(run.value("reg", "metrics"))->find("registration_scale"), 10.0, 0.5);
  bool warned = false;
  for (const auto& w : run.reporter.node_warnings)
    warned |= w.find("the target looks to be in millimetres where the source is in centimetres") != std::string::npos;
  EXPECT_TRUE(warned);
  auto faces = [&](const std::string& id) { return *value_cast<Metrics>(run.value(id, "metrics"))->find("subdivided_faces"); };
  EXPECT_GT(faces("sub_cm"), double(m.neutral.n_faces()));  // the brow raise is refined
  EXPECT_EQ(faces("sub_mm"), faces("sub_cm"));
  EXPECT_GT(faces("sub_mm_raw"), faces("sub_cm"));
}

// Landmarks without typing all 68: a procedural face of another resolution
// and identity, 8 of its landmarks given (eye and mouth corners, nose tip,
// chin, two brow points); face.complete_landmarks finds the other 60 by
// registering a reference that has them all. Each found landmark lies near
// the face's true one (it knows them: the procedural face is the truth);
// with 4 given the face is found without markers first, the 4 kept.
TEST(CompleteLandmarks, EightGivenLandmarksFindTheRestNearTheTruth) {
  test::load_all_nodes();
  test::TempDir d;
  const std::vector<int> kGiven = {36, 45, 30, 48, 54, 8, 19, 24};
  const FaceModel truth = make_procedural_face({44});
  auto given = [&](const std::vector<int>& which) {
    std::string s;
    for (int k = 0; k < 68; ++k) {
      const bool keep = std::find(which.begin(), which.end(), k) != which.end();
      s += (k ? ", " : "") + std::to_string(keep ? truth.landmarks[size_t(k)] : -1);
    }
    return s;
  };
  auto graph = [&](const std::string& name, const std::vector<int>& which) {
    return d.write(name, "nodes:\n"
                         "  target_model: {type: face.procedural, params: {rows: 44}}\n"
                         "  face: {type: face.instance, in: {model: target_model.model}, params: {identity: [0.8, -0.5, 0.3, 0.6]}}\n"
                         "  partial: {type: face.from_mesh, in: {mesh: face.mesh}, params: {landmarks: [" + given(which) + "]}}\n"
                         "  reference: {type: face.procedural, params: {rows: 60}}\n"
                         "  complete: {type: face.complete_landmarks, in: {model: partial.model, reference: reference.model}}\n");
  };
  test::GraphRun run(graph("g.yaml", kGiven), d.path / "cache");
  ASSERT_EQ(run.count(NodeStatus::Failed), 0u) << run.exec->results()[run.index("complete")].error;
  const FaceModel& done = value_cast<FaceModelValue>(run.value("complete", "model"))->model;
  const TriMesh& face = value_cast<FaceModelValue>(run.value("partial", "model"))->model.neutral;
  ASSERT_EQ(done.landmarks.size(), 68u);
  double worst = 0, worst_jaw = 0, sum = 0;
  int n = 0;
  for (size_t k = 0; k < 68; ++k) {
    if (std::find(kGiven.begin(), kGiven.end(), int(k)) != kGiven.end()) {
      EXPECT_EQ(done.landmarks[k], truth.landmarks[k]);  // given ones are kept
      continue;
    }
    ASSERT_GE(done.landmarks[k], 0) << "landmark " << k;
    const double e = (face.point(TriMesh::VertexHandle(done.landmarks[k])) - face.point(TriMesh::VertexHandle(truth.landmarks[k]))).norm();
    // The jaw line's points (0-16) may slide along it: a contour has no
    // feature to pin a point to (since the outline is smooth, its points
    // are no longer the staircase's corners).
    if (k <= 16) worst_jaw = std::max(worst_jaw, e);
    else worst = std::max(worst, e);
    sum += e, ++n;
  }
  std::printf("found %d landmarks: mean %.3f cm, worst %.3f cm (the jaw line's %.3f) from the truth\n", n, sum / n, worst,
              worst_jaw);
  EXPECT_EQ(n, 60);
  EXPECT_LT(sum / n, 0.3);  // cm, on a face about 20 cm tall
  EXPECT_LT(worst, 1.0);
  EXPECT_LT(worst_jaw, 1.5);
  auto m = value_cast<Metrics>(run.value("complete", "metrics"));
  EXPECT_EQ(*m->find("landmarks_given"), 8.0);
  EXPECT_EQ(*m->find("landmarks_found"), 60.0);
  EXPECT_EQ(value_cast<Vector>(run.value("complete", "landmarks"))->value.size(), 68);

  // Fewer than 5 given: the face is found without markers, the given kept.
  test::GraphRun few(graph("few.yaml", {36, 45, 30, 48}), d.path / "cache");
  ASSERT_EQ(few.count(NodeStatus::Failed), 0u) << few.exec->results()[few.index("complete")].error;
  const FaceModel& rough = value_cast<FaceModelValue>(few.value("complete", "model"))->model;
  auto fm = value_cast<Metrics>(few.value("complete", "metrics"));
  EXPECT_EQ(*fm->find("landmarks_automatic"), 1.0);
  EXPECT_GT(*fm->find("landmark_search_fit"), 0.85);
  EXPECT_GT(*fm->find("registration_surface_rms"), 0.0);  // the registration's own report, not defaults
  EXPECT_LT(*fm->find("registration_surface_rms"), 0.1);
  double few_sum = 0;
  for (size_t k = 0; k < 68; ++k) {
    if (k == 36 || k == 45 || k == 30 || k == 48) { EXPECT_EQ(rough.landmarks[k], truth.landmarks[k]); continue; }
    few_sum += (face.point(TriMesh::VertexHandle(rough.landmarks[k])) - face.point(TriMesh::VertexHandle(truth.landmarks[k]))).norm();
  }
  EXPECT_LT(few_sum / 64, 0.4);
  const Eigen::VectorXd& residual = value_cast<Vector>(few.value("complete", "residual"))->value;
  ASSERT_EQ(residual.size(), 68);
  EXPECT_EQ(residual[36], 0.0);
  EXPECT_GT(residual.maxCoeff(), 0.0);
  // The picture's marks: a disc per landmark, given (-1) and found (1).
  auto marked = value_cast<Mesh>(few.value("complete", "marked"));
  ASSERT_TRUE(marked->scalar_props.count("landmark"));
  const auto h = marked->scalar_props.at("landmark");
  int given_marks = 0, found_marks = 0;
  for (auto v : marked->mesh.vertices()) given_marks += marked->mesh.property(h, v) == -1, found_marks += marked->mesh.property(h, v) == 1;
  EXPECT_GE(given_marks, 4);
  EXPECT_GE(found_marks, 50);  // distinct vertices (on this coarse face a disc is its vertex; some landmarks share one)
}
