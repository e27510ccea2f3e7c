// Landmarks with none given (nodes/stages/registration/complete_landmarks.h,
// align_unmarked.h): a face in any pose and unit, a whole head, and the
// real MediaPipe and ICT meshes get their 68 iBUG points found by laying
// the procedural reference on them without markers, then registering it.
// Each is compared with an independent truth: the procedural face's own
// landmarks (a height field over its UV square: the same point at any
// resolution), ICT-FaceKit's published list, MediaPipe's 18 numbered points.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "base/geometry/boundary_loops.h"
#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/ict_facekit.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "nodes/stages/face_model/procedural_head.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "nodes/stages/registration/complete_landmarks.h"
#include "test_support.h"

using namespace furrow;
namespace fs = std::filesystem;

namespace {

struct Found {
  double mean = 0, worst = 0;
  int compared = 0;
  LandmarkCompletion completion;
};

// The reference's bends the node uses (face.complete_landmarks' articulations).
std::vector<ReferenceArticulation> bends_of(const FaceModel& reference) {
  std::vector<ReferenceArticulation> bends;
  for (const std::string& name : kReferenceArticulations)
    if (const int e = reference.expression_index(name); e >= 0) bends.push_back({name, rows_of(reference.expression_deltas.col(e))});
  return bends;
}

// Landmarks found with none given, against `truth` (-1: not compared), in
// the face's units divided by `unit` (so cm for every case).
Found find_and_compare(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const std::vector<int>& truth, double unit = 1) {
  static const FaceModel reference = make_procedural_face({60});
  Found f;
  f.completion = complete_landmarks(triangles_of(reference.neutral), positions_of(reference.neutral), reference.landmarks, F, V,
                                    std::vector<int>(68, -1), bends_of(reference));
  double sum = 0;
  for (size_t k = 0; k < truth.size(); ++k) {
    if (truth[k] < 0) continue;
    const double e = (V.row(f.completion.landmarks[k]) - V.row(truth[k])).norm() / unit;
    sum += e, f.worst = std::max(f.worst, e), ++f.compared;
  }
  f.mean = f.compared ? sum / f.compared : 0;
  std::printf("  %d compared: mean %.3f cm, worst %.3f cm; alignment fit %.3f, inner %.3f (runner-up %.3f) of %d starts; bent by %s\n",
              f.compared, f.mean, f.worst, f.completion.alignment.fit, f.completion.alignment.inner_fit,
              f.completion.alignment.runner_up_fit, f.completion.alignment.starts,
              fmt::format("{:.3g}", fmt::join(f.completion.articulation_weights, ", ")).c_str());
  return f;
}

Eigen::Matrix3d turned(double ax, double ay, double az) {
  return (Eigen::AngleAxisd(az, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(ay, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(ax, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// The 18 of the iBUG 68 that MediaPipe's numbering has (graphs/lib/target_mediapipe.yaml).
std::vector<std::pair<int, int>> mediapipe_numbered() {
  return {{8, 152}, {17, 70},  {21, 107}, {22, 336}, {26, 300}, {27, 168}, {30, 1},   {33, 2},  {36, 33},
          {39, 133}, {42, 362}, {45, 263}, {48, 61},  {51, 0},   {54, 291}, {57, 17}, {62, 13}, {66, 14}};
}

const FaceModel& target_model() {
  static const FaceModel m = make_procedural_face({44});
  return m;
}

Eigen::MatrixX3d target_face() {
  Eigen::VectorXd id = Eigen::VectorXd::Zero(target_model().n_identity_modes());
  const double w[] = {0.8, -0.5, 0.3, 0.6};
  for (int k = 0; k < 4 && k < id.size(); ++k) id[k] = w[k];
  return identity_face(target_model(), id);
}

}  // namespace

namespace {

// A bust from a face region: below the eyes, its rim hangs down into a neck
// that widens into shoulders and a chest (rings of the rim, each lower,
// further out and a little forward), one connected surface with the face.
TriMesh bust_of(const TriMesh& face) {
  const Eigen::MatrixX3d V = positions_of(face);
  const Eigen::MatrixX3i F = triangles_of(face);
  std::vector<std::vector<TriMesh::VertexHandle>> loops = boundary_loops(face);
  const auto rim = *std::max_element(loops.begin(), loops.end(), [](const auto& a, const auto& b) { return a.size() < b.size(); });
  const Eigen::RowVector3d lo = V.colwise().minCoeff(), hi = V.colwise().maxCoeff(), mid = 0.5 * (lo + hi);
  const double height = hi.y() - lo.y(), cut = mid.y();
  // The rim's run below `cut`, in loop order (the loop may start inside it).
  const size_t n = rim.size();
  size_t start = 0;
  while (start < n && !(V(rim[start].idx(), 1) >= cut && V(rim[(start + 1) % n].idx(), 1) < cut)) ++start;
  std::vector<int> run;
  for (size_t i = 1; i <= n; ++i) {
    const int v = rim[(start + i) % n].idx();
    if (V(v, 1) >= cut) break;
    run.push_back(v);
  }
  const int rings = 10;
  Eigen::MatrixX3d out(V.rows() + Eigen::Index(run.size()) * rings, 3);
  out.topRows(V.rows()) = V;
  std::vector<Eigen::RowVector3i> tris;
  for (Eigen::Index t = 0; t < F.rows(); ++t) tris.push_back(F.row(t));
  auto id = [&](int ring, size_t i) { return ring == 0 ? run[i] : int(V.rows()) + (ring - 1) * int(run.size()) + int(i); };
  for (int r = 1; r <= rings; ++r) {
    const double t = double(r) / rings;
    for (size_t i = 0; i < run.size(); ++i) {
      const Eigen::RowVector3d p = V.row(run[i]);
      const double side = (p.x() - mid.x());
      out.row(id(r, i)) = Eigen::RowVector3d(mid.x() + side * (1 + 2.2 * t * t), p.y() - 0.9 * height * t, p.z() - 0.3 * height * t + 0.25 * height * t * t);
    }
    for (size_t i = 0; i + 1 < run.size(); ++i) {
      // The rim's edge i -> i + 1 runs along its boundary halfedge, which
      // no face uses: these triangles take it in that direction.
      tris.push_back({id(r - 1, i), id(r - 1, i + 1), id(r, i + 1)});
      tris.push_back({id(r - 1, i), id(r, i + 1), id(r, i)});
    }
  }
  Eigen::MatrixX3i T(Eigen::Index(tris.size()), 3);
  for (size_t i = 0; i < tris.size(); ++i) T.row(Eigen::Index(i)) = tris[i];
  return mesh_from_arrays(T, out);
}

}  // namespace

TEST(LandmarksFound, AFaceInAnyPoseAndUnitWithNoneGiven) {
  const FaceModel& m = target_model();
  const Eigen::MatrixX3i F = triangles_of(m.neutral);
  const Eigen::MatrixX3d V = target_face();
  std::printf("as built (cm):\n");
  const Found plain = find_and_compare(F, V, m.landmarks);
  EXPECT_EQ(plain.compared, 68);
  EXPECT_LT(plain.mean, 0.4);
  EXPECT_LT(plain.worst, 1.5);
  EXPECT_GT(plain.completion.alignment.inner_fit, kCloseFaceFit);
  EXPECT_TRUE(plain.completion.automatic);
  std::printf("turned 70, -40, 150 degrees, in mm, moved 2 m:\n");
  const Eigen::Matrix3d R = turned(1.2, -0.7, 2.6);
  const Eigen::MatrixX3d W = ((10 * V * R.transpose()).rowwise() + Eigen::RowVector3d(2000, -500, 300));
  const Found posed = find_and_compare(F, W, m.landmarks, 10);
  EXPECT_LT(posed.mean, 0.4);
  EXPECT_LT(posed.worst, 1.5);
  EXPECT_NEAR(posed.completion.alignment.transform.scale, 10, 1.5);  // mm per cm
}

// The procedural face with its jaw open and its eyes closed, found with the
// procedural reference bent by its own jawOpen and eyeBlinks.
TEST(LandmarksFound, AFaceWithItsJawOpenAndEyesClosed) {
  const FaceModel& m = target_model();
  Eigen::VectorXd id = Eigen::VectorXd::Zero(m.n_identity_modes());
  const double w[] = {0.8, -0.5, 0.3, 0.6};
  for (int k = 0; k < 4 && k < id.size(); ++k) id[k] = w[k];
  for (const double jaw : {0.6, 1.0}) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(m.n_expressions());
    e[m.expression_index("jawOpen")] = jaw;
    e[m.expression_index("eyeBlink_L")] = e[m.expression_index("eyeBlink_R")] = 1;
    std::printf("jaw open %.1f, eyes closed:\n", jaw);
    const Found f = find_and_compare(triangles_of(m.neutral), expression_face(m, id, e), m.landmarks);
    EXPECT_LT(f.mean, 0.4);
    EXPECT_LT(f.worst, 1.5);
    ASSERT_EQ(f.completion.articulation_weights.size(), 3u);
    EXPECT_NEAR(f.completion.articulation_weights[0], jaw, 0.25);
  }
}

// A mesh that holds no face: a clear error, not 68 vertices picked anywhere.
TEST(LandmarksFound, NoFaceIsAClearError) {
  TriMesh box;
  std::vector<TriMesh::VertexHandle> v;
  for (int k = 0; k < 8; ++k) v.push_back(box.add_vertex(TriMesh::Point(k & 1 ? 20 : 0, k & 2 ? 20 : 0, k & 4 ? 20 : 0)));
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) box.add_face(v[q[0]], v[q[1]], v[q[2]]), box.add_face(v[q[0]], v[q[2]], v[q[3]]);
  try {
    find_and_compare(triangles_of(box), positions_of(box), {});
    ADD_FAILURE() << "no error for a box";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("give at least 5 landmarks"), std::string::npos) << e.what();
  }
}

TEST(LandmarksFound, AWholeHeadWithNoneGiven) {
  const FaceModel& m = target_model();
  const TriMesh head = close_into_head(mesh_with_positions(m.neutral, target_face()));
  const Eigen::MatrixX3d V = positions_of(head);
  ASSERT_GT(V.rows(), Eigen::Index(m.n_vertices()));
  std::printf("closed into a head (%d vertices):\n", int(V.rows()));
  const Found f = find_and_compare(triangles_of(head), V, m.landmarks);
  EXPECT_LT(f.mean, 0.4);
  EXPECT_LT(f.worst, 1.5);
}

TEST(LandmarksFound, MediaPipeAndIctWithNoneGiven) {
  const fs::path mp = test::shared_data() / "mediapipe-canonical" / "canonical_face_model.obj";
  const fs::path ict = test::shared_data() / "ict-facekit-face";
  if (!fs::exists(mp) && !fs::exists(ict)) GTEST_SKIP() << test::shared_data() << " has neither MediaPipe nor ICT (see README: Data)";
  if (fs::exists(mp)) {
    // MediaPipe's numbering has 18 of the 68 (graphs/lib/target_mediapipe.yaml).
    std::vector<int> truth(68, -1);
    for (auto [k, v] : mediapipe_numbered()) truth[size_t(k)] = v;
    MeshReadOptions o;
    const TriMesh mesh = read_mesh(mp, o);
    std::printf("MediaPipe canonical face (%d vertices):\n", int(mesh.n_vertices()));
    const Found f = find_and_compare(triangles_of(mesh), positions_of(mesh), truth);
    // With 8 of its 18 given, the other 10 land 0.45 cm off on average; with
    // none, the pitch the real face's shape leaves (8-10 degrees) adds about
    // half a centimetre. Upside down they would be 8 cm off.
    EXPECT_LT(f.mean, 1.3);
    EXPECT_LT(f.worst, 2.5);
    EXPECT_LT(f.completion.alignment.inner_fit, kCloseFaceFit);  // the reason they are refused by default
  }
  if (fs::exists(ict / "vertex_indices.json")) {
    IctOptions o;
    o.identities = 0;
    o.expressions = {"browInnerUp_L"};
    const FaceModel m = load_ict_facekit(ict, o);
    std::printf("ICT-FaceKit face region (%d vertices):\n", int(m.n_vertices()));
    const Found f = find_and_compare(triangles_of(m.neutral), positions_of(m.neutral), m.landmarks);
    // ICT's own landmark convention differs from the procedural face's: even
    // with 8 given the other 60 land 0.94 cm from ICT's list on average.
    EXPECT_LT(f.mean, 2.0);
    EXPECT_LT(f.worst, 4.5);
  }
}

// A real face as the reference (ICT-FaceKit's, with its 68 landmarks) finds
// MediaPipe's landmarks without markers where the procedural one is 1 cm
// off: the pitch a real face's forehead and chin give the procedural face
// is not there between two real faces.
namespace {

bool has_ict() { return fs::exists(test::shared_data() / "ict-facekit-face" / "vertex_indices.json"); }

// ICT-FaceKit with the expressions the search bends its reference by, and
// `identities` of its 100 identity modes.
FaceModel load_ict_with_bends(int identities) {
  IctOptions o;
  o.identities = identities;
  o.expressions = {"jawOpen", "eyeBlink_L", "eyeBlink_R"};
  return load_ict_facekit(test::shared_data() / "ict-facekit-face", o);
}

// ICT's mean face: the reference face.ict gives the transfer graphs (which has every expression).
const FaceModel& ict_reference() {
  static const FaceModel m = load_ict_with_bends(0);
  return m;
}

// People of ICT's first 40 identity modes (of 100: the reading is most of the tests' time).
const FaceModel& ict_people() {
  static const FaceModel m = load_ict_with_bends(40);
  return m;
}

Eigen::VectorXd ict_person(int person) {
  std::mt19937_64 rng(11 + uint64_t(person));
  std::normal_distribution<double> normal(0, ict_people().identity_sigma);
  Eigen::VectorXd w(ict_people().n_identity_modes());
  for (Eigen::Index k = 0; k < w.size(); ++k) w[k] = normal(rng);
  return w;
}

struct IctFound {
  double mean = 0, worst = 0;
  std::vector<double> bends;  // jawOpen, eyeBlink_L, eyeBlink_R
  std::string summary;
};

// An ICT person's face as a face region, a closed head or a bust; its
// landmarks found with ICT's mean face and none given, against ICT's list.
IctFound find_on_ict_person(const Eigen::MatrixX3d& face, const std::string& kind) {
  const FaceModel& people = ict_people();
  const FaceModel& reference = ict_reference();
  const TriMesh alone = mesh_with_positions(people.neutral, face);
  const TriMesh mesh = kind == "head" ? close_into_head(alone) : kind == "bust" ? bust_of(alone) : alone;
  const Eigen::MatrixX3d V = positions_of(mesh);
  const LandmarkCompletion c = complete_landmarks(triangles_of(reference.neutral), positions_of(reference.neutral), reference.landmarks,
                                                  triangles_of(mesh), V, std::vector<int>(68, -1), bends_of(reference));
  IctFound f;
  double sum = 0;
  int n = 0, far_at = -1;
  for (size_t k = 0; k < people.landmarks.size(); ++k) {
    if (people.landmarks[k] < 0 || c.landmarks[k] < 0) continue;
    const double e = (V.row(c.landmarks[k]) - V.row(people.landmarks[k])).norm();
    sum += e, ++n;
    if (e > f.worst) f.worst = e, far_at = int(k);
  }
  f.mean = sum / std::max(n, 1);
  f.bends = c.articulation_weights;
  f.summary = fmt::format("{} compared, mean {:.3f} cm, worst {:.3f} cm (landmark {}); inner fit {:.3f}; bent by {:.3g}", n, f.mean,
                          f.worst, far_at, c.alignment.inner_fit, fmt::join(f.bends, ", "));
  return f;
}

}  // namespace

TEST(LandmarksFound, ARealReferenceFindsARealFacesLandmarks) {
  const fs::path mp = test::shared_data() / "mediapipe-canonical" / "canonical_face_model.obj";
  const fs::path ict = test::shared_data() / "ict-facekit-face";
  if (!fs::exists(mp) || !fs::exists(ict / "vertex_indices.json"))
    GTEST_SKIP() << test::shared_data() << " lacks MediaPipe or ICT (see README: Data)";
  const FaceModel& reference = ict_reference();
  const TriMesh mesh = read_mesh(mp);
  const Eigen::MatrixX3d V = positions_of(mesh);
  const LandmarkCompletion c = complete_landmarks(triangles_of(reference.neutral), positions_of(reference.neutral), reference.landmarks,
                                                  triangles_of(mesh), V, std::vector<int>(68, -1), bends_of(reference));
  double sum = 0, worst = 0;
  int n = 0;
  for (auto [k, v] : mediapipe_numbered()) {
    const double e = (V.row(c.landmarks[size_t(k)]) - V.row(v)).norm();
    sum += e, worst = std::max(worst, e), ++n;
  }
  std::printf("ICT as the reference on MediaPipe: %d compared, mean %.3f cm, worst %.3f cm; inner fit %.3f\n", n, sum / n, worst,
              c.alignment.inner_fit);
  EXPECT_LT(sum / n, 0.3);  // measured 0.107
  EXPECT_GT(c.alignment.inner_fit, kCloseFaceFit);
  // MediaPipe as a bust (a neck, shoulders and a chest below its face:
  // another topology than ICT's). Before the search started on the
  // target's top and on the inner face alone: 3.5 cm off, inner fit 0.64
  // (the reference's ears and neck pulled onto the shoulders).
  const TriMesh bust = bust_of(mesh);
  const Eigen::MatrixX3d B = positions_of(bust);
  const LandmarkCompletion b = complete_landmarks(triangles_of(reference.neutral), positions_of(reference.neutral), reference.landmarks,
                                                  triangles_of(bust), B, std::vector<int>(68, -1), bends_of(reference));
  double bsum = 0, bworst = 0;
  for (auto [k, v] : mediapipe_numbered()) {
    const double e = (B.row(b.landmarks[size_t(k)]) - B.row(v)).norm();
    bsum += e, bworst = std::max(bworst, e);
  }
  std::printf("ICT as the reference on MediaPipe as a bust: mean %.3f cm, worst %.3f cm; inner fit %.3f, fit %.3f, %d starts, scale %.3f\n", bsum / n, bworst,
              b.alignment.inner_fit, b.alignment.fit, b.alignment.starts, b.alignment.transform.scale);
  EXPECT_LT(bsum / n, 0.3);  // measured 0.139
  EXPECT_LT(bworst, 1.0);    // 0.895
}


// ICT-FaceKit people the search never saw (its identity modes at random
// weights; the search's reference is ICT's mean face, which has none of
// them), as face regions, closed into whole heads and as busts (a neck,
// shoulders and a chest hanging from the face's rim), found with none
// given: against ICT's own landmark list on each.
TEST(LandmarksFound, IctPeopleNeverSeenAsFacesHeadsAndBusts) {
  if (!has_ict()) GTEST_SKIP() << test::shared_data() << " lacks ICT-FaceKit (see README: Data)";
  double worst_mean = 0, worst = 0;
  for (int person = 0; person < 3; ++person) {
    const Eigen::MatrixX3d face = identity_face(ict_people(), ict_person(person));
    for (const char* kind : {"face", "head", "bust"}) {
      const IctFound f = find_on_ict_person(face, kind);
      std::printf("ICT person %d as a %s: %s\n", person, kind, f.summary.c_str());
      worst_mean = std::max(worst_mean, f.mean), worst = std::max(worst, f.worst);
      // A neutral face keeps the reference unbent, or nearly: measured at most 0.25 (a blink).
      for (double w : f.bends) EXPECT_LE(w, 0.25) << "person " << person << " as a " << kind;
    }
  }
  // Measured: mean 0.012-0.050 cm, worst 0.26-0.41 cm (the issue asks 0.3 and 1).
  EXPECT_LT(worst_mean, 0.3);
  EXPECT_LT(worst, 1.0);
}

// The same people with their jaws open and their eyes closed: a reference
// with its mouth shut and its eyes open put the chin and lower lip on the
// open mouth's lips (1.0 cm off on average, 4.4 at worst) until the search
// bent it by its own jawOpen and eyeBlinks (articulate_reference.h).
TEST(LandmarksFound, IctPeopleWithTheirJawsOpenAndEyesClosed) {
  if (!has_ict()) GTEST_SKIP() << test::shared_data() << " lacks ICT-FaceKit (see README: Data)";
  const FaceModel& people = ict_people();
  double worst_mean = 0, worst = 0;
  struct Case { const char* kind; double jaw, blink; };
  for (int person = 0; person < 3; ++person)
    for (const Case c : {Case{"face", 1, 1}, Case{"bust", 0.5, 0}, Case{"head", 1, 1}}) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(people.n_expressions());
      e[people.expression_index("jawOpen")] = c.jaw;
      e[people.expression_index("eyeBlink_L")] = e[people.expression_index("eyeBlink_R")] = c.blink;
      const IctFound f = find_on_ict_person(expression_face(people, ict_person(person), e), c.kind);
      std::printf("ICT person %d as a %s, jaw open %.1f, eyes closed %.1f: %s\n", person, c.kind, c.jaw, c.blink, f.summary.c_str());
      worst_mean = std::max(worst_mean, f.mean), worst = std::max(worst, f.worst);
      EXPECT_NEAR(f.bends[0], c.jaw, 0.25) << "jawOpen, person " << person << " as a " << c.kind;
    }
  // Measured: mean 0.028-0.139 cm, worst 0.30-0.75 cm (an eyelid of person 2, its blinks not taken).
  EXPECT_LT(worst_mean, 0.3);
  EXPECT_LT(worst, 1.0);
}

// Five landmarks given (the eye corners, the nose tip, the mouth corners:
// what the picking page asks for first) pin the pose but not an open jaw:
// the reference is bent from where they place it, as in the search.
TEST(LandmarksFound, FiveGivenOnAnOpenMouthBendTheReferenceToo) {
  if (!has_ict()) GTEST_SKIP() << test::shared_data() << " lacks ICT-FaceKit (see README: Data)";
  const FaceModel& people = ict_people();
  const FaceModel& reference = ict_reference();
  double worst_mean = 0, worst = 0;
  for (int person = 0; person < 3; ++person) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(people.n_expressions());
    e[people.expression_index("jawOpen")] = e[people.expression_index("eyeBlink_L")] = e[people.expression_index("eyeBlink_R")] = 1;
    const Eigen::MatrixX3d V = expression_face(people, ict_person(person), e);
    std::vector<int> given(68, -1);
    for (int k : {30, 36, 45, 48, 54}) given[size_t(k)] = people.landmarks[size_t(k)];
    const LandmarkCompletion c = complete_landmarks(triangles_of(reference.neutral), positions_of(reference.neutral), reference.landmarks,
                                                    triangles_of(people.neutral), V, given, bends_of(reference));
    EXPECT_FALSE(c.automatic);
    double sum = 0, far = 0;
    int n = 0;
    for (size_t k = 0; k < 68; ++k) {
      if (people.landmarks[k] < 0 || c.landmarks[k] < 0 || given[k] >= 0) continue;
      const double d = (V.row(c.landmarks[k]) - V.row(people.landmarks[k])).norm();
      sum += d, far = std::max(far, d), ++n;
    }
    std::printf("ICT person %d, jaw open, eyes closed, 5 given: the other %d %.3f cm off on average, %.3f at worst; bent by %s\n", person, n,
                sum / n, far, fmt::format("{:.3g}", fmt::join(c.articulation_weights, ", ")).c_str());
    worst_mean = std::max(worst_mean, sum / n), worst = std::max(worst, far);
    ASSERT_EQ(c.articulation_weights.size(), 3u);
    EXPECT_NEAR(c.articulation_weights[0], 1.0, 0.125);
  }
  // Measured: 0.035-0.092 cm on average, 0.75 at worst (unbent: 0.71-0.81 and 4.6).
  EXPECT_LT(worst_mean, 0.3);
  EXPECT_LT(worst, 1.0);
}
