// OBJ reading: seams and permuted UVs kept per corner, polygons triangulated,
// broken files rejected with file and line; the real ICT-FaceKit and MediaPipe
// meshes from ../shared/data (skipped when absent).
#include <gtest/gtest.h>

#include <cstdlib>
#include <set>

#include "graph/types/mesh.h"
#include "nodes/mesh_io/obj_reader.h"
#include "test_meshes.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {
fs::path shared_data() {
  if (const char* e = std::getenv("FURROW_DATA")) return e;
  return fs::path(FURROW_SOURCE_DIR) / ".." / "shared" / "data";
}

std::string error_of(const fs::path& p, ObjReadOptions o = {}) {
  try {
    read_obj(p, o);
  } catch (const MeshReadError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ObjReader, RoundTripKeepsPositionsAndSeamUVs) {
  TempDir d;
  auto mesh = test::two_triangles_with_seam(false);
  const TriMesh& t = mesh->mesh;
  mesh->export_to(d.path / "seam.obj");
  ObjReport rep;
  TriMesh back = read_obj(d.path / "seam.obj", {}, &rep);
  ASSERT_EQ(back.n_vertices(), 4u);
  ASSERT_EQ(back.n_faces(), 2u);
  EXPECT_TRUE(rep.has_uvs);
  EXPECT_EQ(rep.uvs, 6u);
  for (auto v : t.vertices()) EXPECT_EQ(back.point(TriMesh::VertexHandle(v.idx())), t.point(v));
  for (auto f : t.faces()) {
    auto fb = TriMesh::FaceHandle(f.idx());
    std::map<int, TriMesh::TexCoord2D> want, got;
    for (auto h : t.fh_range(f)) want[t.to_vertex_handle(h).idx()] = t.texcoord2D(h);
    for (auto h : back.fh_range(fb)) got[back.to_vertex_handle(h).idx()] = back.texcoord2D(h);
    EXPECT_EQ(want, got) << "face " << f.idx();
  }
}

TEST(ObjReader, TriangulatesPolygonsAndResolvesNegativeIndices) {
  TempDir d;
  auto p = d.write("quad.obj", "# a quad and a triangle\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\nf 1 2 3 4\nf -4 -1 -3\n");
  ObjReport rep;
  TriMesh m = read_obj(p, {}, &rep);
  EXPECT_EQ(rep.polygons, 2u);
  EXPECT_EQ(m.n_faces(), 3u);
  EXPECT_FALSE(rep.has_uvs);
}

TEST(ObjReader, DropsDegenerateAndOutsideFaces) {
  TempDir d;
  auto p = d.write("deg.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 4\nf 1 2 4\nf 2 3 4\n");
  ObjReport rep;
  TriMesh m = read_obj(p, {}, &rep);
  EXPECT_EQ(rep.dropped_degenerate, 2u);  // collinear 1-2-3 and repeated 1-1-4
  EXPECT_EQ(m.n_faces(), 2u);
  ObjReadOptions keep3;
  keep3.keep_vertices = 3;
  EXPECT_NE(error_of(p, keep3).find("no usable faces"), std::string::npos);
}

TEST(ObjReader, BrokenFilesNameFileAndLine) {
  TempDir d;
  EXPECT_NE(error_of(d.write("a.obj", "v 0 0 0\nv 1 0 0\nf 1 2 9\n")).find("a.obj:3: vertex index in '9' is out of range"),
            std::string::npos);
  EXPECT_NE(error_of(d.write("b.obj", "v 0 0 0\nv nan 0 0\n")).find("b.obj:2: coordinate 'nan' is not finite"),
            std::string::npos);
  EXPECT_NE(error_of(d.write("c.obj", "v 0 0 zero\n")).find("c.obj:1: 'zero' is not a number"), std::string::npos);
  EXPECT_NE(error_of(d.write("e.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/1 2/1 3/1\nf 1 2 3\n"))
                .find("e.obj:6: faces with and without texture coordinates are mixed"),
            std::string::npos);
  EXPECT_NE(error_of(d.write("f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1/1 2/1 3/1\n")).find("f.obj:4: texture index"),
            std::string::npos);
  EXPECT_NE(error_of(d.path / "missing.obj").find("missing.obj: cannot open"), std::string::npos);
  // Three triangles on one edge: non-manifold; strict mode names the line.
  auto nm = d.write("nm.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  ObjReport rep;
  read_obj(nm, {}, &rep);
  EXPECT_EQ(rep.dropped_non_manifold, 1u);
  ObjReadOptions strict;
  strict.strict_manifold = true;
  EXPECT_NE(error_of(nm, strict).find("nm.obj:8: this face makes the mesh non-manifold"), std::string::npos);
}

TEST(ObjReader, MediaPipeCanonicalFaceKeepsPermutedUVs) {
  fs::path f = shared_data() / "mediapipe-canonical" / "canonical_face_model.obj";
  if (!fs::exists(f)) GTEST_SKIP() << "MediaPipe canonical face not found at " << f << " (see README, Data)";
  ObjReport rep;
  TriMesh m = read_obj(f, {}, &rep);
  EXPECT_EQ(m.n_vertices(), 468u);
  EXPECT_EQ(m.n_faces(), 898u);
  EXPECT_EQ(rep.uvs, 468u);
  // The first face is "f 174/43 ...": vertex 174 must carry vt 43, not vt 174.
  std::ifstream in(f);
  std::vector<TriMesh::TexCoord2D> vt;
  std::string line;
  while (std::getline(in, line))
    if (line.rfind("vt ", 0) == 0) {
      std::istringstream ss(line.substr(3));
      double u, v;
      ss >> u >> v;
      vt.emplace_back(u, v);
    }
  auto f0 = TriMesh::FaceHandle(0);
  bool found = false;
  for (auto h : m.fh_range(f0))
    if (m.to_vertex_handle(h).idx() == 173) {
      found = true;
      EXPECT_EQ(m.texcoord2D(h), vt[42]);
      EXPECT_NE(m.texcoord2D(h), vt[173]);
    }
  EXPECT_TRUE(found);
}

TEST(ObjReader, IctFaceRegionLoadsEveryPolygonWithUVs) {
  fs::path f = shared_data() / "ict-facekit-face" / "generic_neutral_mesh.obj";
  if (!fs::exists(f)) GTEST_SKIP() << "ICT-FaceKit face region not found at " << f << " (see README, Data)";
  ObjReport rep;
  TriMesh m = read_obj(f, {}, &rep);
  EXPECT_EQ(m.n_vertices(), 9409u);
  EXPECT_EQ(rep.polygons, 9230u);
  EXPECT_EQ(rep.uvs, 9547u);
  EXPECT_EQ(rep.dropped_degenerate + rep.dropped_non_manifold + rep.dropped_outside, 0u);
  EXPECT_GT(m.n_faces(), 9230u);  // quads became two triangles
  // Its 138 duplicated vt entries repeat the same coordinates inside the face
  // region (the seams it has are with other regions); UVs lie in [0,1]^2.
  for (auto h : m.halfedges())
    if (!m.is_boundary(h)) {
      auto t = m.texcoord2D(h);
      ASSERT_TRUE(t[0] >= 0 && t[0] <= 1 && t[1] >= 0 && t[1] <= 1);
    }
}
