// glTF 2.0 in and out (nodes/mesh_io/gltf_reader.h, gltf_writer.h,
// meshopt_gltf.h): a face with named morph targets and a clip written and
// read back, plain and meshopt-compressed; quantized positions under a node
// transform and a sparse target, as gltfpack and exporters write them;
// broken files named.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "grid_mesh.h"
#include "nodes/mesh_io/glb_container.h"
#include "nodes/mesh_io/gltf_reader.h"
#include "nodes/mesh_io/gltf_writer.h"
#include "nodes/mesh_io/mesh_file.h"
#include "test_support.h"

using namespace furrow;
namespace fs = std::filesystem;

namespace {

// A 21 × 21 grid whose UVs have a seam down the middle (the right half's u
// shifted by 0.5): glTF must split the seam's vertices, the reader weld them.
GltfMorphMesh seamed_face() {
  const auto g = furrow::testing::grid_mesh(21);
  GltfMorphMesh m;
  m.F = g.F;
  m.V = g.V;
  m.corner_uv.resize(g.F.rows(), 6);
  for (Eigen::Index f = 0; f < g.F.rows(); ++f) {
    const bool right = (g.V(g.F(f, 0), 0) + g.V(g.F(f, 1), 0) + g.V(g.F(f, 2), 0)) / 3 > 0.5;
    for (int c = 0; c < 3; ++c) {
      m.corner_uv(f, 2 * c) = g.V(g.F(f, c), 0) + (right ? 0.5 : 0.0);
      m.corner_uv(f, 2 * c + 1) = g.V(g.F(f, c), 1);
    }
  }
  // jawOpen lowers the bottom row; browInnerUp lifts the top two rows' z.
  Eigen::MatrixX3d jaw = Eigen::MatrixX3d::Zero(g.V.rows(), 3);
  Eigen::MatrixX3d brow = jaw;
  for (Eigen::Index v = 0; v < g.V.rows(); ++v) {
    if (g.V(v, 1) < 0.1) jaw(v, 1) = -0.25;
    if (g.V(v, 1) > 0.7) brow(v, 2) = 0.125 * g.V(v, 1);
  }
  m.morph_names = {"jawOpen", "browInnerUp"};
  m.morph_deltas = {jaw, brow};
  m.clip_name = "take";
  m.clip_times = {0.0, 0.5, 1.0};
  m.clip_weights.resize(3, 2);
  m.clip_weights << 0, 0, 1, 0.25, 0.5, 1;
  return m;
}

fs::path write_file(const test::TempDir& d, const std::string& name, const std::string& bytes) {
  std::ofstream(d.path / name, std::ios::binary) << bytes;
  return d.path / name;
}

std::string error_reading(const fs::path& p) {
  try {
    read_gltf(p);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "no error";
}

}  // namespace

TEST(Gltf, AFaceWithMorphTargetsAndAClipRoundTripsPlainAndMeshoptCompressed) {
  const test::TempDir d;
  const GltfMorphMesh m = seamed_face();
  const std::string plain = write_glb(m), packed = write_glb(m, {.meshopt = true});
  // Compression pays on morph targets that are mostly zero.
  EXPECT_LT(packed.size(), plain.size() / 3) << plain.size() << " plain, " << packed.size() << " compressed";
  size_t seam_copies = 0;  // the (vertex, uv) pairs beyond one per vertex
  {
    std::set<std::tuple<int, double, double>> pairs;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f)
      for (int c = 0; c < 3; ++c) pairs.insert({m.F(f, c), m.corner_uv(f, 2 * c), m.corner_uv(f, 2 * c + 1)});
    seam_copies = pairs.size() - size_t(m.V.rows());
  }
  ASSERT_EQ(seam_copies, 21u);  // the column at x = 0.5
  const auto packed_json = nlohmann::json::parse(split_glb(packed, "x").json);
  ASSERT_TRUE(packed_json.contains("extensionsRequired"));
  EXPECT_EQ(packed_json["extensionsRequired"][0], "EXT_meshopt_compression");
  for (const auto& [name, bytes] : {std::pair{"plain.glb", plain}, std::pair{"packed.glb", packed}}) {
    SCOPED_TRACE(name);
    const GltfScene s = read_gltf(write_file(d, name, bytes));
    EXPECT_EQ(s.meshes, 1u);
    EXPECT_EQ(s.welded, seam_copies);  // the seam's glTF copies, merged back
    ASSERT_EQ(s.soup.positions.size(), size_t(m.V.rows()));
    ASSERT_EQ(s.soup.polygons.size(), size_t(m.F.rows()));
    // Positions come back in the order of first use, and meshopt's index codec
    // may rotate a triangle's corners (its winding kept): compare each
    // triangle's corners with the rotation that fits them.
    double worst = 0, worst_uv = 0, worst_delta = 0;
    for (Eigen::Index f = 0; f < m.F.rows(); ++f) {
      const auto& poly = s.soup.polygons[size_t(f)];
      auto at = [&](int c) { const auto& p = s.soup.positions[size_t(poly[size_t(c)].v)]; return Eigen::Vector3d(p[0], p[1], p[2]); };
      int turn = 0;
      for (int r = 1; r < 3; ++r)
        if ((at(r) - m.V.row(m.F(f, 0)).transpose()).norm() < (at(turn) - m.V.row(m.F(f, 0)).transpose()).norm()) turn = r;
      for (int c = 0; c < 3; ++c) {
        const PolygonCorner& k = poly[size_t((c + turn) % 3)];
        const auto& p = s.soup.positions[size_t(k.v)];
        worst = std::max(worst, (Eigen::Vector3d(p[0], p[1], p[2]) - m.V.row(m.F(f, c)).transpose()).norm());
        const auto& t = s.soup.uvs[size_t(k.t)];
        worst_uv = std::max({worst_uv, std::abs(t[0] - m.corner_uv(f, 2 * c)), std::abs(t[1] - m.corner_uv(f, 2 * c + 1))});
        for (size_t j = 0; j < 2; ++j) {
          const auto& q = s.morph_deltas[j][size_t(k.v)];
          worst_delta = std::max(worst_delta, (Eigen::Vector3d(q[0], q[1], q[2]) - m.morph_deltas[j].row(m.F(f, c)).transpose()).norm());
        }
      }
    }
    EXPECT_LT(worst, 1e-6);  // float32
    EXPECT_LT(worst_uv, 1e-6);
    EXPECT_LT(worst_delta, 1e-6);
    EXPECT_EQ(s.morph_names, m.morph_names);
    ASSERT_EQ(s.clips.size(), 1u);
    EXPECT_EQ(s.clips[0].name, "take");
    EXPECT_EQ(s.clips[0].names, m.morph_names);
    ASSERT_EQ(s.clips[0].times.size(), 3u);
    EXPECT_DOUBLE_EQ(s.clips[0].times[1], 0.5);
    EXPECT_TRUE(s.clips[0].weights.isApprox(m.clip_weights, 1e-6)) << s.clips[0].weights;
  }
  // Through read_mesh: one surface (no seam left open: the grid's one rim), the targets as vertex scalars.
  MeshReadReport rep;
  VertexScalars scalars;
  MeshReadOptions o;
  o.orient = true;
  const TriMesh mesh = read_mesh(d.path / "packed.glb", o, &rep, &scalars);
  EXPECT_EQ(mesh.n_vertices(), 441u);
  EXPECT_EQ(rep.boundary_loops, 1u);
  EXPECT_EQ(scalars.count("morph_jawOpen_y"), 1u);
  EXPECT_EQ(scalars.count("morph_browInnerUp_z"), 1u);
}

TEST(Gltf, QuantizedPositionsUnderANodeTransformAndASparseTargetAreRead) {
  // KHR_mesh_quantization as gltfpack writes it: normalized shorts, the scale
  // and offset in the node's transform; a morph target stored sparsely.
  std::string bin;
  auto put16 = [&](int16_t v) { bin.append(reinterpret_cast<const char*>(&v), 2); };
  for (int16_t v : {32767, 0, 0, 0, 0, 32767, 0, 0, 0, 0, 0, 0}) put16(v);  // (1,0,0) (0,1,0) (0,0,0), each padded to 8 bytes
  for (int16_t v : {0, 1, 2}) put16(v);
  put16(0);  // pad to 4
  const size_t sparse_index_at = bin.size();
  put16(2), put16(0);
  const size_t sparse_value_at = bin.size();
  for (int16_t v : {0, 16384, 0, 0}) put16(v);
  const nlohmann::json j = {
      {"asset", {{"version", "2.0"}}},
      {"extensionsUsed", {"KHR_mesh_quantization"}},
      {"extensionsRequired", {"KHR_mesh_quantization"}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}, {"translation", {1, 0, 0}}, {"scale", {2, 2, 2}}}}},
      {"meshes", {{{"extras", {{"targetNames", {"lift"}}}},
                   {"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"targets", {{{"POSITION", 2}}}}}}}}}},
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 24}, {"byteStride", 8}},
                       {{"buffer", 0}, {"byteOffset", 24}, {"byteLength", 6}},
                       {{"buffer", 0}, {"byteOffset", sparse_index_at}, {"byteLength", 4}},
                       {{"buffer", 0}, {"byteOffset", sparse_value_at}, {"byteLength", 8}}}},
      {"accessors",
       {{{"bufferView", 0}, {"componentType", 5122}, {"normalized", true}, {"count", 3}, {"type", "VEC3"},
         {"min", {0, 0, 0}}, {"max", {32767, 0, 32767}}},
        {{"bufferView", 1}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}},
        {{"componentType", 5122}, {"normalized", true}, {"count", 3}, {"type", "VEC3"},
         {"min", {0, 0, 0}}, {"max", {0, 16384, 0}},
         {"sparse", {{"count", 1}, {"indices", {{"bufferView", 2}, {"componentType", 5123}}}, {"values", {{"bufferView", 3}}}}}}}}};
  const test::TempDir d;
  const GltfScene s = read_gltf(write_file(d, "quantized.glb", join_glb({j.dump(), bin})));
  ASSERT_EQ(s.soup.positions.size(), 3u);
  const auto& a = s.soup.positions[0];
  EXPECT_NEAR(a[0], 3, 1e-9);  // 1 + 2 · 1
  EXPECT_NEAR(s.soup.positions[1][1], 2, 1e-9);
  EXPECT_NEAR(s.soup.positions[2][0], 1, 1e-9);
  EXPECT_NEAR(s.morph_deltas[0][2][1], 2 * 16384 / 32767.0, 1e-9);  // the node's scale, not its translation
  EXPECT_EQ(s.morph_deltas[0][0][1], 0);
}

TEST(Gltf, BrokenFilesAreErrorsNamingTheFile) {
  const test::TempDir d;
  const std::string good = write_glb(seamed_face(), {.meshopt = true});
  EXPECT_NE(error_reading(write_file(d, "cut.glb", good.substr(0, good.size() / 2))).find("cut.glb: the GLB header says"), std::string::npos);
  EXPECT_NE(error_reading(write_file(d, "text.gltf", "{ not json")).find("text.gltf: not a readable glTF 2.0 file"), std::string::npos)
      << error_reading(d.path / "text.gltf");
  // Compressed bytes damaged: meshoptimizer's decoder refuses them, and the view is named.
  GlbParts p = split_glb(good, "x");
  for (size_t i = 0; i < p.bin.size(); ++i) p.bin[i] = char(0xA5);
  const std::string e = error_reading(write_file(d, "damaged.glb", join_glb(p)));
  EXPECT_NE(e.find("damaged.glb: bufferViews["), std::string::npos) << e;
  EXPECT_NE(e.find("could not decode"), std::string::npos) << e;
  // A scene of no triangles.
  const nlohmann::json empty = {{"asset", {{"version", "2.0"}}}, {"nodes", {{{"name", "x"}}}}};
  EXPECT_NE(error_reading(write_file(d, "empty.gltf", empty.dump())).find("empty.gltf: the scene has no triangles"), std::string::npos)
      << error_reading(d.path / "empty.gltf");
}
