// Users' meshes as targets, end to end through graphs/lib/target_mesh.yaml
// as `furrow run` runs it: loaded with the hygiene, landmarks found with
// none given, the procedural face's brow raise borrowed by Eq. 11 and
// checked. The meshes are ones the project makes itself (the procedural
// face closed into a whole head) written as users' tools write them: in mm
// and in m, reversed and half-reversed, with a hole and stray vertices; and
// the real MediaPipe and ICT meshes, without landmark lists. Each gives a
// plausible result (the brows go up, the back of the head stays, nothing
// flips) and each repaired mesh gives the clean mesh's result within a
// stated tolerance.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <sstream>

#include "base/geometry/mesh_arrays.h"
#include "base/geometry/similarity.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/ict_facekit.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "nodes/stages/face_model/procedural_head.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "obj_writer.h"
#include "run_furrow.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::read_json;
using furrow::test::sh;
using furrow::test::TempDir;
using furrow::test::write_obj;
namespace fs = std::filesystem;

namespace {

const FaceModel& face_model() {
  static const FaceModel m = make_procedural_face({40});
  return m;
}

// The whole head: a face of another identity than the donor's, closed.
const TriMesh& head() {
  static const TriMesh h = [] {
    Eigen::VectorXd id = Eigen::VectorXd::Zero(face_model().n_identity_modes());
    const double w[] = {-0.5, 0.7, -0.3, 0.4};
    for (int k = 0; k < 4 && k < id.size(); ++k) id[k] = w[k];
    return close_into_head(mesh_with_positions(face_model().neutral, identity_face(face_model(), id)));
  }();
  return h;
}

struct TargetRun {
  int code = -1;
  std::string out;
  Eigen::MatrixX3d neutral, raised;  // the borrowed frames (the mesh as loaded: strays dropped)
  nlohmann::json check, landmarks;    // Eq. 11's check (worst frame), face.complete_landmarks' metrics
};

// What a user says of the mesh beside the file (lib/borrowed_expressions.yaml's vars).
struct Said {
  std::string landmarks = "[]";   // target_landmarks
  std::string units = "auto";     // target_units
  fs::path landmarks_file;        // target_landmarks_file
  std::string loose = "fail";     // target_landmarks_loose
  std::string reference = "donor";  // landmark_reference (ict: ICT-FaceKit from ../shared/data)
  Said with_landmarks(std::string v) const { Said s = *this; s.landmarks = std::move(v); return s; }
  Said with_units(std::string v) const { Said s = *this; s.units = std::move(v); return s; }
  Said with_landmarks_file(fs::path v) const { Said s = *this; s.landmarks_file = std::move(v); return s; }
  Said with_loose(std::string v) const { Said s = *this; s.loose = std::move(v); return s; }
  Said with_reference(std::string v) const { Said s = *this; s.reference = std::move(v); return s; }
};

// lib/target_mesh.yaml on `mesh` with a neutral and a brow-raise keyframe.
// The landmarks it used are written to landmarks.csv.
TargetRun run_target(const TempDir& d, const std::string& name, const fs::path& mesh, const Said& said = {}) {
  d.write(name + ".yaml", fmt::format(R"(
vars:
  target_units: {}
  target_landmarks_file: !path "{}"
  target_landmarks_loose: {}
  landmark_reference: {}
  ict_folder: !path "{}"
include:
  t:
    file: {}
    vars:
      rows: 40
      target_mesh: {}
      target_landmarks: {}
      keyframes: [neutral, browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1]
nodes:
  worst: {{type: metrics.gather, in: {{frames: t.expression_metrics}}, params: {{stats: [max]}}}}
outputs:
  faces: t.faces
  check: {{from: worst.metrics, file: check.json}}
  landmarks: {{from: t.landmarks.metrics, file: landmarks.json}}
  landmark_list: {{from: t.landmarks.landmarks, file: landmarks.csv}}
)",
                                      said.units, said.landmarks_file.string(), said.loose, said.reference,
                                      (test::shared_data() / "ict-facekit-face").string(),
                                      (fs::path(FURROW_SOURCE_DIR) / "graphs" / "lib" / "target_mesh.yaml").string(), mesh.string(),
                                      said.landmarks));
  TargetRun r;
  const auto res = sh("run " + name + ".yaml --out " + name + " --cache c", d.path);
  r.code = res.code, r.out = res.out;
  if (r.code != 0) return r;
  r.neutral = positions_of(read_mesh(d.path / name / "faces" / "000000.obj"));
  r.raised = positions_of(read_mesh(d.path / name / "faces" / "000001.obj"));
  r.check = read_json(d.path / name / "check.json");
  r.landmarks = read_json(d.path / name / "landmarks.json");
  return r;
}

double rms(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) { return std::sqrt((a - b).rowwise().squaredNorm().mean()); }

// The brow raise came over and nothing else moved much: the mid-brow
// landmarks go up, the back of the head (its last vertex, the pole) stays,
// no triangle flips, the bounding box keeps its size.
void expect_plausible(const TargetRun& r, const std::string& what, double unit = 1) {
  ASSERT_EQ(r.code, 0) << what << "\n" << r.out;
  for (int brow : {19, 24}) {
    const int v = face_model().landmarks[size_t(brow)];
    EXPECT_GT((r.raised(v, 1) - r.neutral(v, 1)) / unit, 0.2) << what << ": brow landmark " << brow;  // cm
  }
  EXPECT_LT((r.raised.bottomRows(1) - r.neutral.bottomRows(1)).norm() / unit, 0.05) << what << ": the back of the head";
  EXPECT_LT(r.check["dt_flipped_max"].get<double>(), 0.005) << what << " " << r.check;
  const Eigen::RowVector3d e0 = r.neutral.colwise().maxCoeff() - r.neutral.colwise().minCoeff();
  const Eigen::RowVector3d e1 = r.raised.colwise().maxCoeff() - r.raised.colwise().minCoeff();
  EXPECT_LT((e1 - e0).cwiseAbs().maxCoeff() / e0.maxCoeff(), 0.02) << what << ": the head kept its size";
}

// A brow raise leaves the mouth: the inner lips (`upper`, `lower`) keep
// their gap and the chin stays. (Eq. 11 once parted a morphable face's lips
// by 2.9 mm in every frame.) Measured: within 0.003 cm and 0.027 cm.
void expect_mouth_stays(const TargetRun& r, int upper, int lower, int chin, const std::string& what) {
  const double gap0 = (r.neutral.row(upper) - r.neutral.row(lower)).norm(), gap1 = (r.raised.row(upper) - r.raised.row(lower)).norm();
  EXPECT_LT(std::abs(gap1 - gap0), 0.05) << what << ": the lips part";
  EXPECT_LT((r.raised.row(chin) - r.neutral.row(chin)).norm(), 0.1) << what << ": the chin moves";
}

bool as_written(int) { return false; }

// The head written clean, and its result: what the repaired ones are held to.
TargetRun run_clean_head(const TempDir& d) {
  return run_target(d, "clean", write_obj(d.path / "head.obj", positions_of(head()), triangles_of(head()), as_written));
}

}  // namespace

// The head in cm, mm and m, reversed, half reversed: the same result.
TEST(MeshTargets, AWholeHeadInAnyUnitAndWindingBorrowsTheExpression) {
  TempDir d;
  const TargetRun clean = run_clean_head(d);
  expect_plausible(clean, "the clean head");
  const Eigen::MatrixX3d V = positions_of(head());
  const Eigen::MatrixX3i F = triangles_of(head());
  ASSERT_EQ(clean.code, 0);
  EXPECT_GT(clean.landmarks["landmark_search_fit"].get<double>(), 0.85) << clean.landmarks;
  std::printf("clean head: %d vertices, brow lift %.3f cm, search fit %.3f\n", int(V.rows()),
              clean.raised(face_model().landmarks[19], 1) - clean.neutral(face_model().landmarks[19], 1),
              clean.landmarks["landmark_search_fit"].get<double>());
  struct Variant {
    std::string name;
    double unit;
    std::function<bool(int)> reverse;
    double tolerance;  // cm RMS against the clean head's result
  };
  const std::vector<Variant> variants = {
      {"mm", 10, as_written, 0.01},
      {"m", 0.01, as_written, 0.01},
      {"reversed", 1, [](int) { return true; }, 1e-4},
      {"half_reversed", 1, [&](int t) { return V(F(t, 0), 0) < 0; }, 1e-4},
  };
  for (const Variant& v : variants) {
    const TargetRun r = run_target(d, v.name, write_obj(d.path / (v.name + ".obj"), v.unit * V, F, v.reverse));
    expect_plausible(r, v.name, v.unit);
    if (r.code != 0) continue;
    const double off = rms(r.raised / v.unit, clean.raised);
    std::printf("%s: %.2e cm RMS from the clean head's result\n", v.name.c_str(), off);
    EXPECT_LT(off, v.tolerance) << v.name;
  }
  // Units stated: right, the same result; wrong, an error that says what the sizes show.
  const fs::path mm = d.path / "mm.obj";
  const TargetRun stated = run_target(d, "stated_mm", mm, Said().with_units("mm"));
  ASSERT_EQ(stated.code, 0) << stated.out;
  EXPECT_LT(rms(stated.raised / 10, clean.raised), 0.01);
  const TargetRun wrong = run_target(d, "stated_cm", mm, Said().with_units("cm"));
  EXPECT_EQ(wrong.code, 1) << wrong.out;
  EXPECT_NE(wrong.out.find("the target is said to be in cm and the source in cm"), std::string::npos) << wrong.out;
  EXPECT_NE(wrong.out.find("it looks like the source in mm"), std::string::npos) << wrong.out;
}

// A hole (the triangles around a cheek vertex) and stray vertices: the
// strays and the hole's centre are dropped, the rest matches the clean
// head's result; the hole is named in the log.
TEST(MeshTargets, AHoleWithStrayVerticesGivesTheCleanResultAroundIt) {
  TempDir d;
  const TargetRun clean = run_clean_head(d);
  ASSERT_EQ(clean.code, 0) << clean.out;
  const Eigen::MatrixX3d V = positions_of(head());
  const Eigen::MatrixX3i F = triangles_of(head());
  int centre = -1;
  for (auto v : head().vertices())
    if (!head().is_boundary(v) && head().point(v)[0] > 2.0 && std::abs(head().point(v)[1]) < 1.0 && v.idx() < int(face_model().n_vertices())) {
      centre = v.idx();
      break;
    }
  ASSERT_GE(centre, 0);
  std::set<int> around;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (F(t, 0) == centre || F(t, 1) == centre || F(t, 2) == centre) around.insert(int(t));
  const TargetRun holed = run_target(d, "holed", write_obj(d.path / "holed.obj", V, F, as_written, 5, around));
  ASSERT_EQ(holed.code, 0) << holed.out;
  EXPECT_NE(holed.out.find("hole"), std::string::npos) << holed.out;
  ASSERT_EQ(holed.raised.rows(), V.rows() - 1);
  // Loaded vertex i is head vertex i, or i + 1 past the dropped centre.
  Eigen::MatrixX3d clean_at(V.rows() - 1, 3);
  for (Eigen::Index i = 0; i < clean_at.rows(); ++i) clean_at.row(i) = clean.raised.row(i < centre ? i : i + 1);
  const double off = rms(holed.raised, clean_at);
  std::printf("holed: %.2e cm RMS from the clean head's result\n", off);
  EXPECT_LT(off, 0.02);
}

// Landmarks given but on other points (the list in reverse order): the
// registrations would look fine by their own measures and put the brow raise
// on the chin, so the markers' fit refuses it, saying what to check.
TEST(MeshTargets, ALandmarkListInAnotherOrderIsRefused) {
  TempDir d;
  const fs::path obj = write_obj(d.path / "head.obj", positions_of(head()), triangles_of(head()), as_written);
  std::string reversed = "[";
  for (size_t k = 0; k < 68; ++k) reversed += (k ? ", " : "") + std::to_string(face_model().landmarks[67 - k]);
  reversed += "]";
  const TargetRun r = run_target(d, "reversed", obj, Said().with_landmarks(reversed));
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("the markers are not the same points on the two faces"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("the same (iBUG 68) order"), std::string::npos) << r.out;
}

// The list furrow wrote out, given back as a file (as a user corrects it):
// the same result; a file with a typo is an error naming its file and line.
TEST(MeshTargets, WrittenLandmarksGivenBackAsAFileGiveTheSameResult) {
  TempDir d;
  const TargetRun found = run_clean_head(d);
  ASSERT_EQ(found.code, 0) << found.out;
  const fs::path list = d.path / "clean" / "landmarks.csv";
  ASSERT_TRUE(fs::exists(list));
  const TargetRun again = run_target(d, "again", d.path / "head.obj", Said().with_landmarks_file(list));
  ASSERT_EQ(again.code, 0) << again.out;
  EXPECT_EQ(again.landmarks["landmarks_given"].get<double>(), 68);
  EXPECT_LT(rms(again.raised, found.raised), 1e-9);
  std::string text = furrow::test::read_text(list);
  text.replace(text.find('\n') + 1, 0, "12x\n");
  d.write("typo.csv", text);
  const TargetRun typo = run_target(d, "typo", d.path / "head.obj", Said().with_landmarks_file(d.path / "typo.csv"));
  EXPECT_EQ(typo.code, 1) << typo.out;
  EXPECT_NE(typo.out.find("typo.csv:2: '12x' is not a vertex index"), std::string::npos) << typo.out;
}

// The real meshes, no landmark list: found, and the expression comes over.
TEST(MeshTargets, MediaPipeAndIctWithoutLandmarksBorrowTheExpression) {
  const fs::path mp = test::shared_data() / "mediapipe-canonical" / "canonical_face_model.obj";
  const fs::path ict = test::shared_data() / "ict-facekit-face" / "generic_neutral_mesh.obj";
  if (!fs::exists(mp) && !fs::exists(ict)) GTEST_SKIP() << test::shared_data() << " has neither MediaPipe nor ICT (see README: Data)";
  TempDir d;
  if (fs::exists(mp)) {
    const std::string given18 =
        "[-1,-1,-1,-1,-1,-1,-1,-1,152,-1,-1,-1,-1,-1,-1,-1,-1,70,-1,-1,-1,107,336,-1,-1,-1,300,168,-1,-1,1,-1,-1,2,-1,-1,"
        "33,-1,-1,133,-1,-1,362,-1,-1,263,-1,-1,61,-1,-1,0,-1,-1,291,-1,-1,17,-1,-1,-1,-1,13,-1,-1,-1,14,-1]";
    // None given: the procedural reference fits a real face loosely, and the
    // landmarks it would find are about 1 cm off (the smile's creases land
    // on the lips): said and stopped, unless the user takes rough ones.
    const TargetRun refused = run_target(d, "mp_refused", mp);
    EXPECT_EQ(refused.code, 1) << refused.out;
    EXPECT_NE(refused.out.find("the reference fits this face's inner face loosely"), std::string::npos) << refused.out;
    EXPECT_NE(refused.out.find("--set landmark_reference=ict"), std::string::npos) << refused.out;
    EXPECT_NE(refused.out.find("--set target_landmarks_loose=warn"), std::string::npos) << refused.out;
    EXPECT_NE(refused.out.find("give at least 5"), std::string::npos) << refused.out;
    const TargetRun found = run_target(d, "mp_found", mp, Said().with_loose("warn"));
    // The advice works on the graph that printed it: the node's own --set,
    // as the message gives it, takes the rough landmarks there too.
    const std::string advice = "--set t/borrowed/model.loose_fit=warn";
    EXPECT_NE(refused.out.find(advice), std::string::npos) << refused.out;
    const auto advised = sh("run mp_refused.yaml --out mp_advised --cache c " + advice, d.path);
    EXPECT_EQ(advised.code, 0) << advised.out;
    EXPECT_EQ(furrow::test::read_text(d.path / "mp_advised" / "landmarks.csv"),
              furrow::test::read_text(d.path / "mp_found" / "landmarks.csv"));
    const TargetRun given = run_target(d, "mp_given", mp, Said().with_landmarks(given18));
    ASSERT_EQ(found.code, 0) << found.out;
    ASSERT_EQ(given.code, 0) << given.out;
    for (int brow : {105, 334}) EXPECT_GT(found.raised(brow, 1) - found.neutral(brow, 1), 0.2) << "MediaPipe brow " << brow;
    expect_mouth_stays(found, 13, 14, 152, "MediaPipe");
    EXPECT_LT(found.check["dt_flipped_max"].get<double>(), 0.005) << found.check;
    const double off = rms(found.raised - found.neutral, given.raised - given.neutral);
    const double own = rms(given.raised, given.neutral);
    std::printf("MediaPipe: the expression with landmarks found is %.3f cm RMS from the one with the 18 given (whose own RMS is %.3f)\n",
                off, own);
    // Taken anyway, found landmarks sit about 1 cm off (the pitch the
    // procedural reference takes on a real face), which moves the brow
    // raise's centre: measured 0.19 cm RMS apart, mostly at the glabella, and
    // the brows lift 0.63 cm against 0.73 with the 18 given. A face placed
    // upside down would not lift the brows at all.
    EXPECT_LT(off, 0.25);
    for (int brow : {105, 334}) {
      const double lift = found.raised(brow, 1) - found.neutral(brow, 1), truth = given.raised(brow, 1) - given.neutral(brow, 1);
      EXPECT_LT(std::abs(lift - truth), 0.25 * truth) << "MediaPipe brow " << brow << ": " << lift << " against " << truth;
    }
    // A real face as the reference (ICT-FaceKit's) finds them closely: no
    // refusal, and the result is the 18-given one's within a fraction.
    if (fs::exists(ict)) {
      const TargetRun real = run_target(d, "mp_ict_reference", mp, Said().with_reference("ict"));
      ASSERT_EQ(real.code, 0) << real.out;
      const double off_real = rms(real.raised - real.neutral, given.raised - given.neutral);
      std::printf("MediaPipe, landmarks found with ICT as the reference: %.3f cm RMS from the 18-given result\n", off_real);
      EXPECT_LT(off_real, 0.5 * off);
    }
  }
  if (fs::exists(ict)) {
    const TargetRun found = run_target(d, "ict_found", ict, Said().with_loose("warn"));
    ASSERT_EQ(found.code, 0) << found.out;
    EXPECT_LT(found.check["dt_flipped_max"].get<double>(), 0.005) << found.check;
    // ICT's own list (vertex_indices.json), independent of the search: the brows go up.
    IctOptions o;
    o.identities = 0;
    o.expressions = {"browInnerUp_L"};
    const FaceModel ict_model = load_ict_facekit(ict.parent_path(), o);
    ASSERT_EQ(found.raised.rows(), Eigen::Index(ict_model.n_vertices()));
    for (int brow : {19, 24}) {
      const int v = ict_model.landmarks[size_t(brow)];
      EXPECT_GT(found.raised(v, 1) - found.neutral(v, 1), 0.2) << "ICT brow landmark " << brow;
    }
    expect_mouth_stays(found, ict_model.landmarks[62], ict_model.landmarks[66], ict_model.landmarks[8], "ICT");
    std::printf("ICT: search fit %.3f, Eq. 11 largest motion %.3f (driving %.3f)\n", found.landmarks["landmark_search_fit"].get<double>(),
                found.check["dt_max_motion_max"].get<double>(), found.check["dt_driving_motion_max"].get<double>());
    // ICT's own face with its jaw open (its jawOpen shape, a file beside the
    // neutral), ICT as the reference: the search bends the reference's jaw
    // open as far, and finds ICT's list (tests/test_landmarks_found.cpp
    // measures people the reference never saw).
    const TargetRun open = run_target(d, "ict_jaw_open", ict.parent_path() / "jawOpen.obj", Said().with_reference("ict"));
    ASSERT_EQ(open.code, 0) << open.out;
    EXPECT_NEAR(open.landmarks["landmark_search_bent_jawOpen"].get<double>(), 1.0, 0.125) << open.landmarks;
    EXPECT_NE(open.out.find("the reference bent by jawOpen"), std::string::npos) << open.out;
    std::istringstream listed(furrow::test::read_text(d.path / "ict_jaw_open" / "landmarks.csv"));
    int same = 0;
    double v = 0;
    for (size_t k = 0; k < ict_model.landmarks.size() && listed >> v; ++k) same += int(v) == ict_model.landmarks[k];
    EXPECT_GE(same, 66) << "of ICT's 68 landmarks found on its jaw-open face";
    EXPECT_LT(open.check["dt_flipped_max"].get<double>(), 0.005) << open.check;
  }
}

namespace {

// A closed sphere (UV rings), appended to V and F.
void add_sphere(Eigen::MatrixX3d& V, Eigen::MatrixX3i& F, const Eigen::RowVector3d& centre, double radius) {
  const int rings = 8, segments = 12, base = int(V.rows());
  std::vector<Eigen::RowVector3d> p = {centre + Eigen::RowVector3d(0, radius, 0)};
  for (int r = 1; r < rings; ++r)
    for (int s = 0; s < segments; ++s) {
      const double th = M_PI * r / rings, ph = 2 * M_PI * s / segments;
      p.push_back(centre + radius * Eigen::RowVector3d(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
    }
  p.push_back(centre - Eigen::RowVector3d(0, radius, 0));
  std::vector<Eigen::RowVector3i> t;
  const int south = int(p.size()) - 1;
  auto ring = [&](int r, int s) { return base + 1 + (r - 1) * segments + (s % segments); };
  for (int s = 0; s < segments; ++s) {
    t.push_back({base, ring(1, s + 1), ring(1, s)});
    t.push_back({base + south, ring(rings - 1, s), ring(rings - 1, s + 1)});
    for (int r = 1; r + 1 < rings; ++r) {
      t.push_back({ring(r, s), ring(r, s + 1), ring(r + 1, s)});
      t.push_back({ring(r, s + 1), ring(r + 1, s + 1), ring(r + 1, s)});
    }
  }
  V.conservativeResize(V.rows() + Eigen::Index(p.size()), 3);
  for (size_t i = 0; i < p.size(); ++i) V.row(base + Eigen::Index(i)) = p[i];
  const Eigen::Index f0 = F.rows();
  F.conservativeResize(f0 + Eigen::Index(t.size()), 3);
  for (size_t i = 0; i < t.size(); ++i) F.row(f0 + Eigen::Index(i)) = t[i];
}

// A curved strip (a row of teeth, a mouth interior): `n` quads along x,
// bent back by `bend` at its ends.
void add_strip(Eigen::MatrixX3d& V, Eigen::MatrixX3i& F, const Eigen::RowVector3d& centre, double width, double height, double bend,
               const Eigen::RowVector3d& back) {
  const int n = 8, base = int(V.rows());
  V.conservativeResize(V.rows() + 2 * (n + 1), 3);
  for (int i = 0; i <= n; ++i) {
    const double u = double(i) / n - 0.5;
    const Eigen::RowVector3d at = centre + Eigen::RowVector3d(u * width, 0, 0) + 4 * u * u * bend * back;
    V.row(base + 2 * i) = at - Eigen::RowVector3d(0, height / 2, 0);
    V.row(base + 2 * i + 1) = at + Eigen::RowVector3d(0, height / 2, 0);
  }
  const Eigen::Index f0 = F.rows();
  F.conservativeResize(f0 + 2 * n, 3);
  for (int i = 0; i < n; ++i) {
    const int a = base + 2 * i;
    F.row(f0 + 2 * i) << a, a + 2, a + 1;
    F.row(f0 + 2 * i + 1) << a + 1, a + 2, a + 3;
  }
}

double largest_distance_change(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  double worst = 0;
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = i + 1; j < a.rows(); ++j) worst = std::max(worst, std::abs((a.row(i) - a.row(j)).norm() - (b.row(i) - b.row(j)).norm()));
  return worst;
}

}  // namespace

// A head in pieces, as game and scan heads come: the skin, and beside it two
// eyeballs, upper and lower teeth and a mouth interior, written before the
// skin in the file. The face piece is found (the largest; with the landmarks
// given, the one that has them), the brow raise and an open jaw come over
// with no flipped triangle, and on every frame each piece is back, moved
// rigidly (its own distances kept): the lower teeth with the chin, the
// upper ones and the eyeballs much less when the jaw opens. The landmarks written are the
// file's indices. (Before: mesh.register stopped, its stiffness system
// singular on the pieces nothing held.)
namespace {

// The angle (degrees) of the rotation that best maps one copy of a piece onto another.
double rotation_angle(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  const Similarity s = furrow::umeyama(Eigen::Matrix3Xd(a.transpose()), Eigen::Matrix3Xd(b.transpose()), false);
  return Eigen::AngleAxisd(s.rotation).angle() * 180 / 3.14159265358979323846;
}

}  // namespace

TEST(MeshTargets, AHeadInPiecesTransfersWithThePiecesCarriedRigidly) {
  TempDir d;
  const Eigen::MatrixX3d skin = positions_of(head());
  const Eigen::MatrixX3i skin_F = triangles_of(head());
  const auto& lm = face_model().landmarks;
  auto at = [&](int k) { return Eigen::RowVector3d(skin.row(lm[size_t(k)])); };
  const Eigen::RowVector3d eye_l = 0.5 * (at(36) + at(39)), eye_r = 0.5 * (at(42) + at(45));
  const Eigen::RowVector3d mouth = 0.5 * (at(62) + at(66));
  Eigen::RowVector3d forward = (at(30) - (eye_l + eye_r + mouth) / 3).normalized();
  const double eye_gap = (eye_r - eye_l).norm();
  Eigen::MatrixX3d V(0, 3);
  Eigen::MatrixX3i F(0, 3);
  std::vector<std::pair<std::string, Eigen::Index>> starts;  // each piece's first vertex
  auto mark = [&](const std::string& name) { starts.push_back({name, V.rows()}); };
  mark("eye_l"), add_sphere(V, F, eye_l - 0.35 * eye_gap * forward, 0.3 * eye_gap);
  mark("eye_r"), add_sphere(V, F, eye_r - 0.35 * eye_gap * forward, 0.3 * eye_gap);
  // The teeth behind the lips, a row above the lips' line and one below.
  const Eigen::RowVector3d up(0, 0.15 * eye_gap, 0);
  mark("teeth_upper"), add_strip(V, F, mouth - 0.15 * eye_gap * forward + up, 0.5 * eye_gap, 0.12 * eye_gap, 0.1 * eye_gap, -forward);
  mark("teeth_lower"), add_strip(V, F, mouth - 0.15 * eye_gap * forward - up, 0.45 * eye_gap, 0.12 * eye_gap, 0.1 * eye_gap, -forward);
  mark("mouth"), add_strip(V, F, mouth - 0.4 * eye_gap * forward, 0.7 * eye_gap, 0.3 * eye_gap, 0.2 * eye_gap, -forward);
  const Eigen::Index pieces_vertices = V.rows();
  starts.push_back({"end", pieces_vertices});
  V.conservativeResize(pieces_vertices + skin.rows(), 3);
  V.bottomRows(skin.rows()) = skin;
  F.conservativeResize(F.rows() + skin_F.rows(), 3);
  F.bottomRows(skin_F.rows()) = (skin_F.array() + int(pieces_vertices)).matrix();
  write_obj(d.path / "pieces.obj", V, F, as_written);

  // The landmarks of the skin, in the file's indices.
  std::string given = "[";
  for (size_t k = 0; k < lm.size(); ++k) given += (k ? "," : "") + std::to_string(lm[k] + int(pieces_vertices));
  given += "]";
  for (const std::string& landmarks : {std::string("[]"), given}) {
    const std::string name = landmarks == "[]" ? "found" : "given";
    d.write(name + ".yaml", fmt::format(R"(
include:
  t:
    file: {}
    vars:
      rows: 40
      target_mesh: {}
      target_landmarks: {}
      keyframes: [neutral, browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1, jawOpen=1, eyeBlink_L=1+eyeBlink_R=1]
nodes:
  whole: {{type: mesh.carry_pieces, foreach: frame, in: {{rest: t.neutral, frame: t.faces, pieces: t.pieces}}}}
  worst: {{type: metrics.gather, in: {{frames: t.expression_metrics}}, params: {{stats: [max]}}}}
outputs:
  whole: whole.mesh
  check: {{from: worst.metrics, file: check.json}}
  pieces: {{from: t.pieces_metrics, file: pieces.json}}
  landmark_list: {{from: t.landmarks.landmarks, file: landmarks.csv}}
)",
                                        (fs::path(FURROW_SOURCE_DIR) / "graphs" / "lib" / "target_mesh.yaml").string(),
                                        (d.path / "pieces.obj").string(), landmarks));
    const auto r = sh("run " + name + ".yaml --out " + name + " --cache c", d.path);
    ASSERT_EQ(r.code, 0) << r.out;
    const auto pieces = read_json(d.path / name / "pieces.json");
    EXPECT_EQ(pieces["pieces"].get<double>(), 5) << pieces;
    EXPECT_EQ(pieces["face_vertices"].get<double>(), double(skin.rows())) << pieces;
    EXPECT_EQ(pieces["pieces_vertices"].get<double>(), double(pieces_vertices)) << pieces;
    EXPECT_LT(read_json(d.path / name / "check.json")["dt_flipped_max"].get<double>(), 0.005);
    std::vector<Eigen::MatrixX3d> frames;
    for (int f = 0; f < 4; ++f) frames.push_back(positions_of(read_mesh(d.path / name / "whole" / fmt::format("{:06d}.obj", f))));
    ASSERT_EQ(frames[0].rows(), V.rows());
    // The whole: the skin first, then the pieces in the file's order.
    auto piece = [&](const Eigen::MatrixX3d& w, size_t k) {
      return Eigen::MatrixX3d(w.middleRows(skin.rows() + starts[k].second, starts[k + 1].second - starts[k].second));
    };
    auto centre_motion = [&](size_t k, int f) { return Eigen::RowVector3d(piece(frames[size_t(f)], k).colwise().mean() - piece(frames[0], k).colwise().mean()); };
    for (size_t k = 0; k + 1 < starts.size(); ++k) {
      // At rest where the file has them; rigid in every frame.
      EXPECT_LT((piece(frames[0], k) - V.middleRows(starts[k].second, starts[k + 1].second - starts[k].second)).cwiseAbs().maxCoeff(), 0.02)
          << name << " " << starts[k].first;
      for (int f = 1; f < 4; ++f)
        EXPECT_LT(largest_distance_change(piece(frames[0], k), piece(frames[size_t(f)], k)), 1e-6) << name << " " << starts[k].first << " frame " << f;
    }
    const Eigen::Index chin = lm[8];
    const double chin_drop = frames[0](chin, 1) - frames[2](chin, 1);
    EXPECT_GT(chin_drop, 0.3) << name << ": the jaw opens";
    EXPECT_GT(-centre_motion(3, 2).y(), 0.6 * chin_drop) << name << ": the lower teeth go down with the chin";
    EXPECT_LT(centre_motion(2, 2).norm(), 0.4 * chin_drop) << name << ": the upper teeth stay with the upper lip";
    for (size_t k : {size_t(0), size_t(1)})
      EXPECT_LT(centre_motion(k, 2).norm(), 0.25 * chin_drop) << name << " " << starts[k].first << " with the jaw open";
    std::printf("%s: chin down %.3f cm; lower teeth %.3f, upper %.3f, eyeballs %.3f / %.3f cm\n", name.c_str(), chin_drop,
                -centre_motion(3, 2).y(), centre_motion(2, 2).norm(), centre_motion(0, 2).norm(), centre_motion(1, 2).norm());
    // The eyes closed: the upper lids come down over the eyeballs, which
    // stay in their sockets (they turn with the head, not with the lids).
    const double lid_drop = frames[0](lm[37], 1) - frames[3](lm[37], 1);
    EXPECT_GT(lid_drop, 0.2) << name << ": the eyes close";
    for (size_t k : {size_t(0), size_t(1)}) {
      EXPECT_LT(centre_motion(k, 3).norm(), 0.1 * lid_drop) << name << " " << starts[k].first << " with the eyes closed";
      EXPECT_LT(rotation_angle(piece(frames[0], k), piece(frames[3], k)), 2.0) << name << " " << starts[k].first << " with the eyes closed";
    }
    std::printf("%s: lids down %.3f cm; eyeballs %.3f / %.3f cm, turned %.2f / %.2f degrees\n", name.c_str(), lid_drop,
                centre_motion(0, 3).norm(), centre_motion(1, 3).norm(), rotation_angle(piece(frames[0], 0), piece(frames[3], 0)),
                rotation_angle(piece(frames[0], 1), piece(frames[3], 1)));
    // The landmarks written are the file's indices (the skin's, offset).
    const std::string csv = furrow::test::read_text(d.path / name / "landmarks.csv");
    std::istringstream in(csv);
    int matched = 0, k = 0;
    for (std::string line; std::getline(in, line) && k < int(lm.size()); ++k)
      if (!line.empty() && std::stol(line) >= 0) {
        EXPECT_GE(std::stol(line), pieces_vertices) << name << " landmark " << k << " on a piece";
        matched += std::stol(line) == lm[size_t(k)] + pieces_vertices;
      }
    if (name == "given") EXPECT_EQ(matched, int(lm.size()));
  }
}

// A head beside a body three times its area (a character's separate meshes),
// the body first in the file, no landmarks given: the face piece is the one
// the reference fits, not the largest; its brows go up.
TEST(MeshTargets, TheFacePieceIsTheOneTheReferenceFitsNotTheLargest) {
  TempDir d;
  const Eigen::MatrixX3d skin = positions_of(head());
  const Eigen::MatrixX3i skin_F = triangles_of(head());
  const Eigen::RowVector3d lo = skin.colwise().minCoeff(), hi = skin.colwise().maxCoeff();
  const double size = (hi - lo).maxCoeff();
  Eigen::MatrixX3d V(0, 3);
  Eigen::MatrixX3i F(0, 3);
  add_sphere(V, F, Eigen::RowVector3d(0.5 * (lo.x() + hi.x()), lo.y() - 1.1 * size, 0.5 * (lo.z() + hi.z())), 1.0 * size);
  const Eigen::Index body = V.rows();
  V.conservativeResize(body + skin.rows(), 3);
  V.bottomRows(skin.rows()) = skin;
  F.conservativeResize(F.rows() + skin_F.rows(), 3);
  F.bottomRows(skin_F.rows()) = (skin_F.array() + int(body)).matrix();
  const TargetRun r = run_target(d, "beside", write_obj(d.path / "beside.obj", V, F, as_written));
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("the reference fits it best"), std::string::npos) << r.out;
  ASSERT_EQ(r.neutral.rows(), skin.rows()) << "the face piece is the head";
  for (int brow : {19, 24}) {
    const int v = face_model().landmarks[size_t(brow)];
    EXPECT_GT(r.raised(v, 1) - r.neutral(v, 1), 0.2) << "brow landmark " << brow;
  }
}
