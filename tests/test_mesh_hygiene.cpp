// Meshes from elsewhere, read with the hygiene options: reversed and
// half-reversed winding made consistent and outward, stray vertices
// dropped with their file indices kept, holes counted; on meshes the
// project makes itself (the procedural face) and on the real MediaPipe and
// ICT-FaceKit meshes (skipped when ../shared/data is absent).
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include "base/geometry/mesh_arrays.h"
#include "base/geometry/mesh_pieces.h"
#include "base/geometry/piece_motion.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "nodes/stages/face_model/procedural_head.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "nodes/values/face_model_value.h"
#include "base/geometry/orient_triangles.h"
#include "graph/api/types/metrics.h"
#include "nodes/values/mesh.h"
#include "obj_writer.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::shared_data;
using furrow::test::TempDir;
using furrow::test::write_obj;
namespace fs = std::filesystem;

namespace {

const TriMesh& face() {
  static const TriMesh m = make_procedural_face({40}).neutral;
  return m;
}

// Each triangle as its vertex cycle starting at its smallest index, so two
// windings compare equal exactly when they agree.
std::multiset<std::array<int, 3>> cycles(const Eigen::MatrixX3i& F) {
  std::multiset<std::array<int, 3>> out;
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    int k = 0;
    for (int j = 1; j < 3; ++j)
      if (F(t, j) < F(t, k)) k = j;
    out.insert({F(t, k), F(t, (k + 1) % 3), F(t, (k + 2) % 3)});
  }
  return out;
}

MeshReadOptions hygiene() {
  MeshReadOptions o;
  o.orient = true, o.drop_unreferenced = true;
  return o;
}

}  // namespace

// The procedural face is written outward; read back with every triangle
// reversed, or with its left half reversed, the hygiene gives the original
// winding, triangle for triangle. Without it, the half-reversed file loses
// faces at the seam (OpenMesh refuses them) and the reversed one faces in.
TEST(MeshHygiene, ReversedAndHalfReversedWindingComeBackOutward) {
  TempDir d;
  const Eigen::MatrixX3d V = positions_of(face());
  const Eigen::MatrixX3i F = triangles_of(face());
  const auto want = cycles(F);
  MeshReadReport rep;
  const TriMesh clean = read_mesh(write_obj(d.path / "clean.obj", V, F, [](int) { return false; }), hygiene(), &rep);
  EXPECT_EQ(rep.reoriented, 0u);
  EXPECT_EQ(rep.components, 1u);
  EXPECT_EQ(cycles(triangles_of(clean)), want);

  const fs::path all = write_obj(d.path / "all.obj", V, F, [](int) { return true; });
  const TriMesh flipped = read_mesh(all, hygiene(), &rep);
  EXPECT_EQ(rep.reoriented, size_t(F.rows()));
  EXPECT_EQ(cycles(triangles_of(flipped)), want);
  EXPECT_NE(cycles(triangles_of(read_mesh(all))), want);  // as written, without the option

  auto left = [&](int t) { return V(F(t, 0), 0) + V(F(t, 1), 0) + V(F(t, 2), 0) < 0; };
  const fs::path half = write_obj(d.path / "half.obj", V, F, left);
  MeshReadReport plain;
  read_mesh(half, {}, &plain);
  EXPECT_GT(plain.dropped_non_manifold, 0u);
  const TriMesh mended = read_mesh(half, hygiene(), &rep);
  EXPECT_EQ(rep.dropped_non_manifold, 0u);
  EXPECT_EQ(rep.non_orientable, 0u);
  EXPECT_EQ(cycles(triangles_of(mended)), want);
  EXPECT_EQ(positions_of(mended), positions_of(clean));
}

// Stray vertices (unused, before the face's) are dropped and each kept
// vertex remembers its index in the file; a hole cut into the cheek is one
// more boundary loop, and vertices only the cut triangles used go too.
TEST(MeshHygiene, StrayVerticesAreDroppedWithTheirFileIndicesAndHolesCounted) {
  TempDir d;
  const Eigen::MatrixX3d V = positions_of(face());
  const Eigen::MatrixX3i F = triangles_of(face());
  MeshReadReport rep;
  read_mesh(write_obj(d.path / "clean.obj", V, F, [](int) { return false; }), hygiene(), &rep);
  const size_t loops = rep.boundary_loops;
  EXPECT_GE(loops, 1u);  // the rim, and eyes or mouth where the face is open

  const TriMesh stray = read_mesh(write_obj(d.path / "stray.obj", V, F, [](int) { return false; }, 7), hygiene(), &rep);
  EXPECT_EQ(rep.dropped_unreferenced, 7u);
  EXPECT_EQ(positions_of(stray), V);
  ASSERT_EQ(rep.source_vertex.size(), size_t(V.rows()));
  for (size_t i = 0; i < rep.source_vertex.size(); ++i) ASSERT_EQ(rep.source_vertex[i], i + 7);

  // The triangles around an interior vertex near the cheek: one hole.
  int centre = -1;
  for (auto v : face().vertices())
    if (!face().is_boundary(v) && face().point(v)[0] > 2.0 && std::abs(face().point(v)[1]) < 1.0) { centre = v.idx(); break; }
  ASSERT_GE(centre, 0);
  std::set<int> around;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (F(t, 0) == centre || F(t, 1) == centre || F(t, 2) == centre) around.insert(int(t));
  const TriMesh holed = read_mesh(write_obj(d.path / "hole.obj", V, F, [](int) { return false; }, 3, around), hygiene(), &rep);
  EXPECT_EQ(rep.boundary_loops, loops + 1);
  EXPECT_EQ(rep.dropped_unreferenced, 4u);  // the 3 strays and the hole's centre
  EXPECT_EQ(holed.n_vertices(), face().n_vertices() - 1);
  EXPECT_EQ(std::count(rep.source_vertex.begin(), rep.source_vertex.end(), size_t(centre + 3)), 0);
}

// A closed shape's winding is outward when its signed volume is positive:
// a tetrahedron written inward is turned as a whole.
TEST(MeshHygiene, AClosedShapeWrittenInwardIsTurnedOutward) {
  const std::vector<TriMesh::Point> p = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  std::vector<std::array<int, 3>> inward = {{0, 1, 2}, {0, 3, 1}, {0, 2, 3}, {1, 3, 2}};  // normals toward the inside
  const OrientationReport r = orient_triangles(inward, p);
  EXPECT_EQ(r.components, 1u);
  EXPECT_EQ(r.components_turned_outward, 1u);
  EXPECT_EQ(r.reversed, 4u);
  double volume = 0;
  for (const auto& t : inward) volume += OpenMesh::dot(p[size_t(t[0])], OpenMesh::cross(p[size_t(t[1])], p[size_t(t[2])])) / 6;
  EXPECT_NEAR(volume, 1.0 / 6.0, 1e-12);
}

// The real meshes are already consistent and outward: the hygiene leaves
// them alone (a check that "outward" means what the project's data means).
TEST(MeshHygiene, TheRealMeshesNeedNoRewinding) {
  const fs::path mp = shared_data() / "mediapipe-canonical" / "canonical_face_model.obj";
  const fs::path ict = shared_data() / "ict-facekit-face" / "generic_neutral_mesh.obj";
  if (!fs::exists(mp) || !fs::exists(ict)) GTEST_SKIP() << "../shared/data absent (see README: Data)";
  MeshReadReport rep;
  const TriMesh m = read_mesh(mp, hygiene(), &rep);
  EXPECT_EQ(rep.reoriented, 0u);
  EXPECT_EQ(rep.dropped_non_manifold, 0u);
  EXPECT_EQ(m.n_vertices(), 468u);
  MeshReadOptions o = hygiene();
  o.keep_vertices = 9409;
  read_mesh(ict, o, &rep);
  EXPECT_EQ(rep.reoriented, 0u);
  std::printf("ICT face region: %zu components, %zu boundary loops, %zu unreferenced dropped\n", rep.components,
              rep.boundary_loops, rep.dropped_unreferenced);
}

// Through the engine: mesh.load rewinds a half-reversed file with 5 stray
// vertices and warns; face.from_mesh, given source_vertex, reads landmark
// lists written against the file's indices, and names a landmark that sat
// on a dropped vertex.
TEST(MeshHygiene, MeshLoadMendsAndFaceFromMeshMapsFileLandmarks) {
  test::load_all_nodes();
  TempDir d;
  const Eigen::MatrixX3d V = positions_of(face());
  const Eigen::MatrixX3i F = triangles_of(face());
  write_obj(d.path / "scan.obj", V, F, [&](int t) { return V(F(t, 0), 0) < 0; }, 5);
  std::string marks = "[";
  for (int k = 0; k < 68; ++k) marks += (k ? ", " : "") + std::to_string(k < 3 ? 5 + 10 * k : -1);
  marks += "]";
  const std::string graph = "nodes:\n  load: {type: mesh.load, params: {file: scan.obj}}\n"
                            "  model: {type: face.from_mesh, in: {mesh: load.mesh, source_vertex: load.source_vertex},"
                            " params: {landmarks: " + marks + "}}\n";
  test::GraphRun run(d.write("g.yaml", graph), d.path / "cache");
  ASSERT_EQ(run.count(NodeStatus::Failed), 0u);
  auto mesh = value_cast<Mesh>(run.value("load", "mesh"));
  EXPECT_EQ(cycles(triangles_of(mesh->mesh)), cycles(F));
  auto m = value_cast<Metrics>(run.value("load", "metrics"));
  EXPECT_EQ(*m->find("mesh_dropped_unreferenced"), 5.0);
  EXPECT_GT(*m->find("mesh_reoriented"), 0.0);
  EXPECT_EQ(*m->find("mesh_dropped_non_manifold"), 0.0);
  bool warned = false;
  for (const auto& w : run.reporter.node_warnings) warned |= w.find("rewound outward") != std::string::npos;
  EXPECT_TRUE(warned);
  auto fm = value_cast<FaceModelValue>(run.value("model", "model"));
  ASSERT_EQ(fm->model.landmarks.size(), 68u);
  EXPECT_EQ(fm->model.landmarks[0], 0);   // file vertex 5: the first after the strays
  EXPECT_EQ(fm->model.landmarks[2], 20);  // file vertex 25
  EXPECT_EQ(fm->model.landmarks[3], -1);

  std::string on_stray = graph;
  on_stray.replace(on_stray.find("[5, "), 4, "[2, ");
  test::GraphRun bad(d.write("bad.yaml", on_stray), d.path / "cache");
  ASSERT_EQ(bad.status("model"), NodeStatus::Failed);
  EXPECT_NE(bad.exec->results()[bad.index("model")].error.find("is file vertex 2, which no triangle uses"), std::string::npos)
      << bad.exec->results()[bad.index("model")].error;
}

// The procedural face closed into a head (the test mesh for whole-head
// targets): one connected piece, its winding consistent and outward (the
// hygiene rewinds nothing), the rim closed (one boundary loop fewer: the
// eyes and mouth stay open), the face's vertices first and unmoved, and a
// skull deeper than it is wide, behind the face.
TEST(MeshHygiene, TheProceduralFaceClosesIntoAWholeHead) {
  TempDir d;
  const TriMesh head = close_into_head(face());
  write_mesh(d.path / "head.obj", head);
  MeshReadReport face_rep, head_rep;
  write_mesh(d.path / "face.obj", face());
  read_mesh(d.path / "face.obj", hygiene(), &face_rep);
  const TriMesh back = read_mesh(d.path / "head.obj", hygiene(), &head_rep);
  EXPECT_EQ(head_rep.components, 1u);
  EXPECT_EQ(head_rep.reoriented, 0u);
  EXPECT_EQ(head_rep.dropped_non_manifold, 0u);
  EXPECT_EQ(head_rep.dropped_degenerate, 0u);
  EXPECT_EQ(head_rep.boundary_loops, face_rep.boundary_loops - 1);
  const Eigen::MatrixX3d V = positions_of(face()), H = positions_of(back);
  ASSERT_GT(H.rows(), V.rows());
  EXPECT_LT((H.topRows(V.rows()) - V).cwiseAbs().maxCoeff(), 1e-6);  // OBJ's digits
  const Eigen::RowVector3d face_lo = V.colwise().minCoeff(), head_lo = H.colwise().minCoeff(), head_hi = H.colwise().maxCoeff();
  EXPECT_LT(head_lo[2], face_lo[2] - 10);  // the back of the head, well behind the face
  std::printf("head: %lld vertices (face %lld), box %.1f x %.1f x %.1f cm\n", (long long)H.rows(), (long long)V.rows(),
              head_hi[0] - head_lo[0], head_hi[1] - head_lo[1], head_hi[2] - head_lo[2]);
}

// Three pieces (a square of two triangles, a lone triangle, a vertex no
// triangle uses) with their areas; the part on some vertices keeps only the
// triangles all of whose corners it has, renumbered, with their UVs.
TEST(MeshPieces, FindsEachPieceWithItsAreaAndCutsAPartOut) {
  Eigen::MatrixX3d V(8, 3);
  V << 5, 5, 5,  // a lone vertex, first
      0, 0, 0, 2, 0, 0, 2, 2, 0, 0, 2, 0,  // a 2 x 2 square
      10, 0, 0, 13, 0, 0, 10, 4, 0;        // a triangle of area 6
  Eigen::MatrixX3i F(3, 3);
  F << 5, 6, 7, 1, 2, 3, 1, 3, 4;
  const MeshPieces p = mesh_pieces(F, V);
  ASSERT_EQ(p.vertices.size(), 3u);
  EXPECT_EQ(p.vertices[0], std::vector<int>{0});
  EXPECT_EQ(p.vertices[1], (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(p.vertices[2], (std::vector<int>{5, 6, 7}));
  EXPECT_EQ(p.triangles, (std::vector<int>{0, 2, 1}));
  EXPECT_DOUBLE_EQ(p.area[1], 4.0);
  EXPECT_DOUBLE_EQ(p.area[2], 6.0);
  EXPECT_EQ(p.piece_of[6], 2);
  Eigen::MatrixXd uv(3, 6);
  for (int t = 0; t < 3; ++t) uv.row(t) << t, 0, t, 1, t, 2;
  const MeshPart square = mesh_part(F, V, uv, p.vertices[1]);
  ASSERT_EQ(square.F.rows(), 2);
  EXPECT_EQ(square.F.row(0), Eigen::RowVector3i(0, 1, 2));
  EXPECT_EQ(square.F.row(1), Eigen::RowVector3i(0, 2, 3));
  EXPECT_EQ(square.corner_uv(0, 0), 1.0);  // the file's second triangle
  EXPECT_EQ(square.V.row(3), V.row(4));
  EXPECT_EQ(square.source, (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(mesh_part(F, V, uv, {1, 2, 5}).F.rows(), 0);  // no triangle has all its corners there
  EXPECT_THROW(mesh_part(F, V, uv, {2, 1}), std::invalid_argument);
}

// A face moved rigidly carries every piece by the same motion, exactly; the
// face shifted where one piece holds on moves that piece by the shift and
// leaves the other; a piece goes with the larger part of its anchors that
// moves together.
TEST(PieceMotion, APieceTakesTheRigidMotionOfTheFaceNearestToIt) {
  const Eigen::MatrixX3d face = positions_of(make_procedural_face({24}).neutral);
  Eigen::MatrixX3d pieces(6, 3);
  const Eigen::RowVector3d a = face.row(10), b = face.row(face.rows() - 10);
  pieces << a + Eigen::RowVector3d(0, 0, -0.5), a + Eigen::RowVector3d(0.3, 0, -0.5), a + Eigen::RowVector3d(0, 0.3, -0.5),
      b + Eigen::RowVector3d(0, 0, -0.5), b + Eigen::RowVector3d(0.3, 0, -0.5), b + Eigen::RowVector3d(0, 0.3, -0.5);
  Eigen::MatrixX3i pieces_F(2, 3);
  pieces_F << 0, 1, 2, 3, 4, 5;
  const PieceAnchors anchors = anchor_pieces(face, pieces_F, pieces);
  ASSERT_EQ(anchors.piece_vertices.size(), 2u);
  for (const auto& an : anchors.anchors) EXPECT_GE(an.size(), size_t(kMinPieceAnchors));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::RowVector3d t(0.5, -1, 2);
  const Eigen::MatrixX3d moved_face = (face * R.transpose()).rowwise() + t;
  const Eigen::MatrixX3d carried = carry_pieces(anchors, face, moved_face, pieces);
  const Eigen::MatrixX3d expected = (pieces * R.transpose()).rowwise() + t;
  EXPECT_LT((carried - expected).cwiseAbs().maxCoeff(), 1e-9);
  // Only the face near the first piece moves (a shift): the first piece
  // follows it, the second stays.
  Eigen::MatrixX3d bent = face;
  for (int f : anchors.anchors[0]) bent.row(f) += Eigen::RowVector3d(0, 0.2, 0);
  const Eigen::MatrixX3d after = carry_pieces(anchors, face, bent, pieces);
  const Eigen::MatrixX3d shifted = pieces.topRows(3).rowwise() + Eigen::RowVector3d(0, 0.2, 0);
  EXPECT_LT((after.topRows(3) - shifted).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((after.bottomRows(3) - pieces.bottomRows(3)).cwiseAbs().maxCoeff(), 1e-9);
  // A third of its anchors move alone (lids closing over an eyeball): the
  // piece goes with the two thirds that stay, exactly; with two thirds
  // moving together, it goes with them.
  const std::vector<int>& held = anchors.anchors[0];
  for (const double share : {1.0 / 3, 2.0 / 3}) {
    Eigen::MatrixX3d lids = face;
    const size_t moving = size_t(share * double(held.size()));
    for (size_t i = 0; i < moving; ++i) lids.row(held[i]) += Eigen::RowVector3d(0, -0.4, 0.1);
    const Eigen::MatrixX3d carried_lids = carry_pieces(anchors, face, lids, pieces);
    const Eigen::MatrixX3d expected_lids =
        share < 0.5 ? Eigen::MatrixX3d(pieces.topRows(3)) : Eigen::MatrixX3d(pieces.topRows(3).rowwise() + Eigen::RowVector3d(0, -0.4, 0.1));
    EXPECT_LT((carried_lids.topRows(3) - expected_lids).cwiseAbs().maxCoeff(), 1e-9) << share << " of the anchors moving";
  }
  EXPECT_THROW(carry_pieces(anchors, face, face.topRows(5), pieces), std::invalid_argument);
}
