// OBJ and PLY: seams and permuted UVs kept per corner, polygons triangulated,
// round trips exact, broken files rejected with file and line (or record and
// byte); the real ICT-FaceKit and MediaPipe meshes from ../shared/data
// (skipped when absent); mesh.load through the engine.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <set>

#include "base/geometry/mesh_arrays.h"
#include "graph/api/types/matrix.h"
#include "nodes/values/mesh.h"
#include "graph/api/types/metrics.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "nodes/stages/mesh_io/obj_reader.h"
#include "nodes/stages/mesh_io/ply_reader.h"
#include "nodes/stages/mesh_io/ply_writer.h"
#include "test_meshes.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::shared_data;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {
std::string error_of(const fs::path& p, MeshReadOptions o = {}) {
  try {
    read_mesh(p, o);
  } catch (const MeshReadError& e) {
    return e.what();
  }
  return "";
}
// Corner UVs of each face keyed by vertex index, so that two meshes with the
// same faces compare equal whatever corner a face starts at.
std::vector<std::map<int, TriMesh::TexCoord2D>> corner_uvs(const TriMesh& m) {
  std::vector<std::map<int, TriMesh::TexCoord2D>> out;
  for (auto f : m.faces()) {
    out.emplace_back();
    for (auto h : m.fh_range(f)) out.back()[m.to_vertex_handle(h).idx()] = m.texcoord2D(h);
  }
  return out;
}

void expect_same_geometry(const TriMesh& a, const TriMesh& b, double uv_tolerance) {
  ASSERT_EQ(a.n_vertices(), b.n_vertices());
  ASSERT_EQ(a.n_faces(), b.n_faces());
  for (auto v : a.vertices()) EXPECT_EQ(a.point(v), b.point(TriMesh::VertexHandle(v.idx()))) << "vertex " << v.idx();
  for (auto f : a.faces()) {
    std::vector<int> fa, fb;
    for (auto v : a.fv_range(f)) fa.push_back(v.idx());
    for (auto v : b.fv_range(TriMesh::FaceHandle(f.idx()))) fb.push_back(v.idx());
    std::sort(fa.begin(), fa.end());
    std::sort(fb.begin(), fb.end());
    EXPECT_EQ(fa, fb) << "face " << f.idx();
  }
  ASSERT_EQ(a.has_halfedge_texcoords2D(), b.has_halfedge_texcoords2D());
  if (!a.has_halfedge_texcoords2D()) return;
  const auto ua = corner_uvs(a), ub = corner_uvs(b);
  for (size_t f = 0; f < ua.size(); ++f)
    for (const auto& [v, t] : ua[f]) {
      ASSERT_TRUE(ub[f].count(v)) << "face " << f;
      EXPECT_NEAR(t[0], ub[f].at(v)[0], uv_tolerance) << "face " << f << " vertex " << v;
      EXPECT_NEAR(t[1], ub[f].at(v)[1], uv_tolerance) << "face " << f << " vertex " << v;
    }
}

std::string bytes_of(std::initializer_list<std::string> parts) {
  std::string s;
  for (const auto& p : parts) s += p;
  return s;
}

template <class T>
std::string big_endian(T v) {
  std::string b(sizeof(T), '\0');
  std::memcpy(b.data(), &v, sizeof(T));
  std::reverse(b.begin(), b.end());  // the test machines are little-endian hosts
  return b;
}

}  // namespace

// Positions cross library boundaries as V × 3 rows; linear models keep
// faces as stacked columns. The conversions must be exact and agree with
// the mesh: row v is vertex v, stacked entry 3v + c its coordinate c.
TEST(MeshArrays, StackedAndRowLayoutsConvertExactlyAndMatchTheMesh) {
  Eigen::VectorXd stacked(12);
  for (Eigen::Index i = 0; i < stacked.size(); ++i) stacked[i] = 0.5 * double(i) - 1.0 / 3.0;
  const Eigen::MatrixX3d rows = rows_of(stacked);
  ASSERT_EQ(rows.rows(), 4);
  for (int v = 0; v < 4; ++v)
    for (int c = 0; c < 3; ++c) EXPECT_EQ(rows(v, c), stacked[3 * v + c]);
  EXPECT_EQ(stacked_of(rows), stacked);
  EXPECT_THROW(rows_of(Eigen::VectorXd::Zero(7)), std::invalid_argument);
  EXPECT_EQ(stacked_of(Eigen::MatrixX3d(0, 3)).size(), 0);

  auto mesh = test::two_triangles_with_seam(false);
  const TriMesh& t = mesh->mesh;
  const Eigen::MatrixX3d V = positions_of(t);
  for (auto v : t.vertices())
    for (int c = 0; c < 3; ++c) EXPECT_EQ(V(v.idx(), c), t.point(v)[c]);
  const TriMesh back = mesh_from_arrays(triangles_of(t), V, corner_uvs_of(t));
  EXPECT_EQ(positions_of(back), V);
  EXPECT_EQ(triangles_of(back), triangles_of(t));
  EXPECT_EQ(corner_uvs_of(back), corner_uvs_of(t));
}

TEST(ObjReader, RoundTripKeepsPositionsAndSeamUVs) {
  TempDir d;
  auto mesh = test::two_triangles_with_seam(false);
  const TriMesh& t = mesh->mesh;
  mesh->export_to(d.path / "seam.obj");
  MeshReadReport rep;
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
  MeshReadReport rep;
  TriMesh m = read_obj(p, {}, &rep);
  EXPECT_EQ(rep.polygons, 2u);
  EXPECT_EQ(m.n_faces(), 3u);
  EXPECT_FALSE(rep.has_uvs);
}

TEST(ObjReader, DropsDegenerateAndOutsideFaces) {
  TempDir d;
  auto p = d.write("deg.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nv 0 1 0\nf 1 2 3\nf 1 1 4\nf 1 2 4\nf 2 3 4\n");
  MeshReadReport rep;
  TriMesh m = read_obj(p, {}, &rep);
  EXPECT_EQ(rep.dropped_degenerate, 2u);  // collinear 1-2-3 and repeated 1-1-4
  EXPECT_EQ(m.n_faces(), 2u);
  MeshReadOptions keep3;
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
  // Indices are whole tokens: these used to read as vertex 2, 1 and 1.
  const std::string tri = "v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\n";
  EXPECT_NE(error_of(d.write("g.obj", tri + "f 2%2/1 1/1 3/1\n")).find("g.obj:5: bad face corner '2%2/1': '2%2' is not an index"),
            std::string::npos);
  EXPECT_NE(error_of(d.write("h.obj", tri + "f 1.9 2 3\n")).find("h.obj:5: bad face corner '1.9'"), std::string::npos);
  EXPECT_NE(error_of(d.write("i.obj", tri + "f 1x 2 3\n")).find("i.obj:5: bad face corner '1x'"), std::string::npos);
  EXPECT_NE(error_of(d.write("j.obj", tri + "f 1/1/q 2/1/1 3/1/1\n")).find("j.obj:5: bad face corner '1/1/q'"), std::string::npos);
  const std::string nul("v 0 0 1\0" "5\n", 10);  // a NUL inside a coordinate used to end it
  EXPECT_NE(error_of(d.write("k.obj", nul)).find("k.obj:1: '1"), std::string::npos);
  // Three triangles on one edge: non-manifold; strict mode names the line.
  auto nm = d.write("nm.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 -1 0\nv 0 0 1\nf 1 2 3\nf 2 1 4\nf 1 2 5\n");
  MeshReadReport rep;
  read_obj(nm, {}, &rep);
  EXPECT_EQ(rep.dropped_non_manifold, 1u);
  MeshReadOptions strict;
  strict.strict_manifold = true;
  EXPECT_NE(error_of(nm, strict).find("nm.obj:8: this face makes the mesh non-manifold"), std::string::npos);
}

TEST(ObjReader, MediaPipeCanonicalFaceKeepsPermutedUVs) {
  fs::path f = shared_data() / "mediapipe-canonical" / "canonical_face_model.obj";
  if (!fs::exists(f)) GTEST_SKIP() << "MediaPipe canonical face not found at " << f << " (see README, Data)";
  MeshReadReport rep;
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
  MeshReadReport rep;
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

TEST(PlyIo, BinaryAndAsciiRoundTripsKeepSeamsAndVertexProperties) {
  TempDir d;
  const TriMesh m = test::two_triangles_with_seam(false)->mesh;
  VertexScalars scalars{{"displacement", {0.25, -1e-7, 3.0, 0.0}}, {"confidence", {1, 0.5, 0.25, 0.125}}};
  for (bool binary : {true, false}) {
    PlyWriteOptions o;
    o.binary = binary;
    o.vertex_scalars = scalars;
    const fs::path p = d.path / (binary ? "b.ply" : "a.ply");
    write_ply(p, m, o);
    EXPECT_NE(test::read_text(p).find(binary ? "format binary_little_endian 1.0" : "format ascii 1.0"), std::string::npos);
    MeshReadReport rep;
    VertexScalars back_scalars;
    const TriMesh back = read_mesh(p, {}, &rep, &back_scalars);
    EXPECT_TRUE(rep.has_uvs);
    EXPECT_EQ(rep.uvs, 6u);  // one per corner: the seam at a and c survives
    expect_same_geometry(m, back, 1e-7);  // texcoords are float, positions double
    EXPECT_EQ(back_scalars, scalars) << (binary ? "binary" : "ascii");
  }
  // OBJ -> PLY -> OBJ: the same mesh.
  write_mesh(d.path / "m.obj", m);
  write_mesh(d.path / "m.ply", read_mesh(d.path / "m.obj"));
  expect_same_geometry(m, read_mesh(d.path / "m.ply"), 1e-7);
}

TEST(PlyIo, ReadsQuadsPerVertexUVsAndSkipsUnknownElements) {
  TempDir d;
  auto p = d.write("quad.ply",
                   "ply\r\nformat ascii 1.0\r\ncomment a quad, a triangle, an edge element\r\nelement vertex 5\r\n"
                   "property float32 x\r\nproperty float32 y\r\nproperty float32 z\r\nproperty float nx\r\nproperty float ny\r\n"
                   "property float nz\r\nproperty float s\r\nproperty float t\r\nproperty uchar red\r\n"
                   "element face 2\r\nproperty list uint8 int32 vertex_index\r\nproperty int flags\r\n"
                   "element edge 1\r\nproperty int vertex1\r\nproperty int vertex2\r\nend_header\r\n"
                   "0 0 0 0 0 1 0 0 255\r\n1 0 0 0 0 1 1 0 128\r\n1 1 0 0 0 1 1 1 0\r\n0 1 0 0 0 1 0 1 7\r\n"
                   "2 0 0 0 0 1 0.5 0.5 9\r\n4 0 1 2 3 17\r\n3 1 4 2 0\r\n0 1\r\n");
  MeshReadReport rep;
  VertexScalars extra;
  const TriMesh m = read_ply(p, {}, &rep, &extra);
  EXPECT_EQ(rep.polygons, 2u);
  EXPECT_EQ(m.n_faces(), 3u);  // the quad became two triangles
  ASSERT_TRUE(rep.has_uvs);
  EXPECT_EQ(rep.uvs, 5u);  // per vertex
  for (auto h : m.halfedges())
    if (!m.is_boundary(h)) {
      const auto v = m.to_vertex_handle(h);
      const auto q = m.point(v);
      if (v.idx() < 4) {
        EXPECT_EQ(m.texcoord2D(h), TriMesh::TexCoord2D(q[0], q[1]));
      }
    }
  ASSERT_EQ(extra.size(), 1u);  // red; normals are recomputed, not kept
  EXPECT_EQ(extra.at("red"), (std::vector<double>{255, 128, 0, 7, 9}));
}

TEST(PlyIo, ReadsBigEndianBinary) {
  TempDir d;
  std::string body;
  const float xyz[4][3] = {{0, 0, 0}, {2, 0, 0}, {0, 2, 0}, {0, 0, 2}};
  for (auto& v : xyz)
    for (float c : v) body += big_endian(c);
  const int faces[2][3] = {{0, 1, 2}, {0, 2, 3}};
  for (auto& f : faces) {
    body += big_endian<uint8_t>(3);
    for (int i : f) body += big_endian<uint16_t>(uint16_t(i));
    body += big_endian<uint8_t>(6);
    for (int k = 0; k < 6; ++k) body += big_endian<double>(0.125 * k);
  }
  auto p = d.write("be.ply", bytes_of({"ply\nformat binary_big_endian 1.0\nelement vertex 4\nproperty float x\nproperty float y\n"
                                       "property float z\nelement face 2\nproperty list uchar ushort vertex_indices\n"
                                       "property list uchar double texcoord\nend_header\n",
                                       body}));
  MeshReadReport rep;
  const TriMesh m = read_ply(p, {}, &rep);
  ASSERT_EQ(m.n_faces(), 2u);
  EXPECT_EQ(m.point(TriMesh::VertexHandle(3)), TriMesh::Point(0, 0, 2));
  EXPECT_EQ(rep.uvs, 6u);  // 3 corners x 2 faces
  // Face 1's corner at vertex 3 is its third: texcoord values 4 and 5.
  for (auto h : m.fh_range(TriMesh::FaceHandle(1)))
    if (m.to_vertex_handle(h).idx() == 3) {
      EXPECT_EQ(m.texcoord2D(h), TriMesh::TexCoord2D(0.5, 0.625));
    }
}

TEST(PlyIo, BrokenFilesNameFileAndPlace) {
  TempDir d;
  const std::string head = "ply\nformat ascii 1.0\nelement vertex 3\nproperty double x\nproperty double y\nproperty double z\n";
  EXPECT_NE(error_of(d.write("a.ply", "plx\n")).find("a.ply:1: not a PLY file"), std::string::npos);
  EXPECT_NE(error_of(d.write("b.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty real x\n")).find("b.ply:4: unknown property type 'real'"),
            std::string::npos);
  EXPECT_NE(error_of(d.write("c.ply", head)).find("c.ply:7: the header has no end_header line"), std::string::npos);
  EXPECT_NE(error_of(d.write("e.ply", head + "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n"))
                .find("e.ply:13: face 0: vertex index 7 is out of range (3 vertices)"),
            std::string::npos);
  EXPECT_NE(error_of(d.write("f.ply", head + "element face 1\nproperty list uchar int vertex_indices\nend_header\n"
                                              "0 0 0\n1 0 0\nnan 1 0\n3 0 1 2\n"))
                .find("f.ply:12: vertex 2: coordinate nan is not finite"),
            std::string::npos);
  EXPECT_NE(error_of(d.write("g.ply", head + "element face 1\nproperty list uchar int vertex_indices\n"
                                              "property list uchar float texcoord\nend_header\n"
                                              "0 0 0\n1 0 0\n0 1 0\n3 0 1 2 4 0 0 1 0\n"))
                .find("g.ply:14: face 0: texcoord has 4 values for 3 corners (needs 6)"),
            std::string::npos);
  EXPECT_NE(error_of(d.write("h.ply", head + "element face 1\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n"))
                .find("h.ply:12: vertex 2: the file ends before all elements are read"),
            std::string::npos);
  // A binary file cut short names the element record and its byte.
  std::string bin = ply_bytes(test::two_triangles_with_seam(false)->mesh);
  bin.resize(bin.size() - 5);
  EXPECT_NE(error_of(d.write("i.ply", bin)).find("i.ply: face 1 (byte "), std::string::npos) << error_of(d.path / "i.ply");
  EXPECT_NE(error_of(d.write("j.stl", "solid\n")).find("j.stl: unknown mesh format '.stl'"), std::string::npos);
}

// What an outside battery found accepted or crashing: each is now an error
// naming the file and the line (or byte), and none reads past the data.
TEST(PlyIo, HeadersThatDisagreeWithTheDataAreErrors) {
  TempDir d;
  const std::string xyz = "property float x\nproperty float y\nproperty float z\n";
  const std::string verts = "0 0 0\n1 0 0\n0 1 0\n1 1 0\n";
  const std::string faces = "element face 2\nproperty list uchar int vertex_indices\n";
  auto expect_error = [&](const std::string& name, const std::string& text, const std::string& want) {
    const std::string e = error_of(d.write(name, text));
    EXPECT_NE(e.find(name + want), std::string::npos) << name << ": " << e;
  };
  // Two vertex elements, u,v on the second: once an out-of-bounds read.
  expect_error("two.ply", "ply\nformat ascii 1.0\nelement vertex 4\n" + xyz + "element vertex 4\nproperty float u\nproperty float v\n" +
                              faces + "end_header\n" + verts + "0 0\n1 0\n0 1\n1 1\n3 0 1 2\n3 1 3 2\n",
               ":7: a second 'vertex' element (the first is on line 3)");
  // A face count lower than the faces in the file: the rest were dropped.
  expect_error("fewer.ply", "ply\nformat ascii 1.0\nelement vertex 4\n" + xyz + "element face 1\nproperty list uchar int vertex_indices\n"
                                "end_header\n" + verts + "3 0 1 2\n3 1 3 2\n",
               ":15: data after the last element's records");
  // A value the properties do not account for.
  expect_error("wide.ply", "ply\nformat ascii 1.0\nelement vertex 4\n" + xyz + faces + "end_header\n0 0 0 9\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3 2\n",
               ":10: vertex 0: more values on the line");
  // An integer property's value must be an integer its type holds.
  expect_error("half.ply", "ply\nformat ascii 1.0\nelement vertex 4\n" + xyz + faces + "end_header\n" + verts + "3.5 0 1 2\n3 1 3 2\n",
               ":14: face 0: '3.5' is not a uchar");
  expect_error("big.ply", "ply\nformat ascii 1.0\nelement vertex 4\n" + xyz + "property uchar red\n" + faces + "end_header\n"
                              "0 0 0 999\n1 0 0 1\n0 1 0 1\n1 1 0 1\n3 0 1 2\n3 1 3 2\n",
               ":11: vertex 0: '999' is not a uchar (an integer from 0 to 255)");
  // A count the file cannot hold fails at once, before any allocation.
  expect_error("huge.ply", "ply\nformat ascii 1.0\nelement vertex 1000000000000\n" + xyz + "end_header\n" + verts,
               ":3: element 'vertex' claims 1000000000000 records, which cannot fit in the 24 bytes left");
  expect_error("longlist.ply", "ply\nformat ascii 1.0\nelement vertex 4\n" + xyz + faces + "end_header\n" + verts + "250 0 1 2\n",
               ":14: face 0: list length 250 is not valid");
  // Binary: trailing bytes are data the header does not count.
  std::string bin = ply_bytes(test::two_triangles_with_seam(false)->mesh);
  expect_error("tail.ply", bin + "xyzw", ": 4 bytes after the last element's records");
  // An element of 10^12 records of nothing has no bytes to read: it is
  // skipped at once (it once looped for minutes, deaf to Ctrl-C).
  const std::string empty_records = "ply\nformat ascii 1.0\nelement vertex 4\n" + xyz + faces + "element nothing 1000000000000\nend_header\n" +
                                    verts + "3 0 1 2\n3 1 3 2\n";
  EXPECT_EQ(read_ply(d.write("nothing.ply", empty_records)).n_faces(), 2u);
}

TEST(PlyIo, MediaPipeThroughPlyKeepsItsPermutedUVs) {
  fs::path f = shared_data() / "mediapipe-canonical" / "canonical_face_model.obj";
  if (!fs::exists(f)) GTEST_SKIP() << "MediaPipe canonical face not found at " << f << " (see README, Data)";
  TempDir d;
  const TriMesh m = read_obj(f);
  write_mesh(d.path / "mp.ply", m);
  expect_same_geometry(m, read_mesh(d.path / "mp.ply"), 1e-7);
  write_mesh(d.path / "mp_ascii.ply", m, {}, true);
  expect_same_geometry(m, read_mesh(d.path / "mp_ascii.ply"), 1e-7);
}

TEST(MeshLoadNode, LoadsPlyWithPropertiesThroughTheEngine) {
  test::load_all_nodes();
  TempDir d;
  auto mesh = test::two_triangles_with_seam(true);
  const auto files = mesh->export_to(d.path / "in.ply");
  ASSERT_EQ(files.size(), 1u);
  auto g = d.write("g.yaml", "nodes:\n  load:\n    type: mesh.load\n    params: {file: in.ply}\n"
                             "outputs:\n  copy: {from: load.mesh, file: copy.ply}\n  report: load.metrics\n");
  test::GraphRun run(g, d.path / "cache");
  ASSERT_EQ(run.count(NodeStatus::Failed), 0u);
  auto out = value_cast<Mesh>(run.value("load", "mesh"));
  ASSERT_TRUE(out);
  expect_same_geometry(mesh->mesh, out->mesh, 1e-7);
  // Scalar property back by name; the vector property back from its _x/_y/_z triplet.
  ASSERT_TRUE(out->scalar_props.count("displacement"));
  ASSERT_TRUE(out->vector_props.count("offset"));
  for (auto v : out->mesh.vertices()) {
    EXPECT_EQ(out->mesh.property(out->scalar_props.at("displacement"), v), 0.01 * v.idx());
    EXPECT_EQ(out->mesh.property(out->vector_props.at("offset"), v), OpenMesh::Vec3d(v.idx(), -v.idx(), 2.0));
  }
  auto metrics = value_cast<Metrics>(run.value("load", "metrics"));
  ASSERT_TRUE(metrics);
  EXPECT_EQ(*metrics->find("mesh_triangles"), 2.0);
}

// mesh.kept_depth against analytic cases: the truth itself keeps all of its
// depth, wrinkles of half the depth (face.wrinkles' depth is a plain factor
// once the fine detail is off) keep exactly half, with half the RMS error;
// matrix.row hands face.wrinkles one subject of face.subjects.
TEST(MeshKeptDepthNode, KeepsAllOfTheTruthAndHalfOfHalfTheDepth) {
  test::load_all_nodes();
  TempDir d;
  auto g = d.write("g.yaml", R"(nodes:
  model: {type: face.procedural, params: {rows: 40}}
  subjects: {type: face.subjects, in: {model: model.model}, params: {count: 3, seed: 4}}
  third: {type: matrix.row, in: {matrix: subjects.identities}, params: {row: -1}}
  expressions: {type: face.expression_set, in: {model: model.model}, params: {expressions: [browDown_L+browDown_R, mouthSmile_L]}}
  truth:
    type: face.wrinkles
    foreach: expression
    in: {model: model.model, identity: third.vector, expression: expressions.expressions}
    params: {fine_detail: 0}
  half:
    type: face.wrinkles
    foreach: expression
    in: {model: model.model, identity: third.vector, expression: expressions.expressions}
    params: {fine_detail: 0, depth: 0.06}
  kept_self: {type: mesh.kept_depth, in: {meshes: truth.coarse, truths: truth.coarse}}
  kept_half: {type: mesh.kept_depth, in: {meshes: half.coarse, truths: truth.coarse}}
  one_frame: {type: seq.slice, in: {frames: half.coarse}, params: {stop: 1}}
  mismatched: {type: mesh.kept_depth, in: {meshes: one_frame.frames, truths: truth.coarse}}
)");
  RunOptions opts;
  opts.keep_going = true;
  test::GraphRun run(g, d.path / "cache", opts);
  auto third = value_cast<Vector>(run.value("third", "vector"));
  auto subjects = value_cast<Matrix>(run.value("subjects", "identities"));
  ASSERT_TRUE(third && subjects);
  EXPECT_EQ(third->value, subjects->value.row(2).transpose());
  auto self = value_cast<Metrics>(run.value("kept_self", "metrics"));
  auto half = value_cast<Metrics>(run.value("kept_half", "metrics"));
  ASSERT_TRUE(self && half);
  ASSERT_GT(*self->find("truth_rms"), 1e-3);  // the frames have wrinkles
  EXPECT_NEAR(*self->find("kept"), 1.0, 1e-12);
  EXPECT_EQ(*self->find("rms"), 0.0);
  EXPECT_NEAR(*half->find("kept"), 0.5, 1e-9);
  EXPECT_NEAR(*half->find("kept_001"), 0.5, 1e-9);
  EXPECT_NEAR(*half->find("rms"), 0.5 * *half->find("truth_rms"), 1e-9);
  EXPECT_NEAR(*half->find("result_rms"), 0.5 * *half->find("truth_rms"), 1e-9);
  EXPECT_EQ(run.status("mismatched"), NodeStatus::Failed);
  EXPECT_NE(run.exec->results()[run.index("mismatched")].error.find("1 frames, 'truths' 2"), std::string::npos)
      << run.exec->results()[run.index("mismatched")].error;
}
