// glTF 2.0 in and out (nodes/stages/mesh_io/gltf_reader.h, gltf_writer.h,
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

#include "base/io/image_codec.h"
#include "base/geometry/mesh_arrays.h"
#include "grid_mesh.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "nodes/stages/mesh_io/glb_container.h"
#include "nodes/stages/mesh_io/gltf_reader.h"
#include "nodes/stages/mesh_io/gltf_writer.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "run_furrow.h"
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

namespace {

// The procedural face rigged as a glTF face is: its neutral and a few of its
// expressions as morph targets named as ARKit rigs name them (browInnerUp
// unsplit, mouthSmileLeft in the long spelling, the blendshape node's name
// before a '.' as in three.js's facecap.glb), and a clip of 4 keys.
GltfMorphMesh rigged_procedural_face(const FaceModel& fm) {
  const Eigen::VectorXd id = (Eigen::VectorXd(4) << 0.5, -0.4, 0.3, 0.2).finished();
  GltfMorphMesh m;
  m.F = triangles_of(fm.neutral);
  m.V = identity_face(fm, id);
  m.corner_uv = corner_uvs_of(fm.neutral);
  const std::vector<std::pair<std::string, std::vector<std::string>>> rig = {
      {"blendShape1.jawOpen", {"jawOpen"}}, {"blendShape1.browInnerUp", {"browInnerUp_L", "browInnerUp_R"}},
      {"blendShape1.mouthSmileLeft", {"mouthSmile_L"}}};
  for (const auto& [name, parts] : rig) {
    m.morph_names.push_back(name);
    m.morph_deltas.push_back(expression_face(fm, id, expression_weights(fm, parts)) - m.V);
  }
  m.clip_name = "take";
  m.clip_times = {0, 0.1, 0.2, 0.3};
  m.clip_weights.resize(4, 3);
  m.clip_weights << 0, 1, 0, 0.3, 0.6, 0, 0.6, 0.3, 0.2, 1, 0, 0.4;  // jaw opens as the brows fall
  return m;
}

}  // namespace

// The route the README gives a rigged face: animate.yaml with target=mesh,
// target_mesh=FACE.glb and performance=FACE.glb (its own clip). The face
// performs with its own targets (no Eq. 11), and the run folder's GLB has
// the clip's frames, the OBJs' vertices, and the first OBJ as its mesh.
TEST(GltfRoute, ARiggedGlbPlaysItsOwnClipThroughAnimateAndComesBackAsAGlb) {
  FURROW_SKIP_WITHOUT_LEARNING();
  const test::TempDir d;
  const FaceModel fm = make_procedural_face({40});
  write_file(d, "face.glb", write_glb(rigged_procedural_face(fm), {.meshopt = true}));
  std::string landmarks = "[";
  for (size_t i = 0; i < fm.landmarks.size(); ++i) landmarks += (i ? "," : "") + std::to_string(fm.landmarks[i]);
  landmarks += "]";
  const std::string graph = (fs::path(FURROW_SOURCE_DIR) / "graphs" / "animate.yaml").string();
  const std::string sets = " --set subjects=3 --set seconds=1.5 --set model_subjects=5 --set map_size=32 --set held_out_subjects=1"
                           " --set vae_epochs=2 --set wen_epochs=2 --set fps=10 --set render_width=120 --set render_height=150"
                           " --set target=mesh --set target_mesh=face.glb --set performance=face.glb --set 'target_landmarks=" +
                           landmarks + "'";
  const auto r = test::sh("run " + graph + " --out A --cache c -j 2" + sets, d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("the face performs 4 frames with its own morph targets (3 of 3 moved)"), std::string::npos) << r.out;
  // Eq. 11 gives the donor's expressions to no frame (6.1's, onto the reference, still runs).
  bool seen = false;
  const auto record = test::read_json(d.path / "A" / "run.json");  // held: a range-for over a temporary's member reads freed memory
  for (const auto& n : record["nodes"])
    if (n["id"] == "wrinkles/target/borrowed/expression_faces") {
      seen = true;
      EXPECT_EQ(n["frames"], 0) << "Eq. 11 ran for a face that performs itself: " << n;
    }
  EXPECT_TRUE(seen);

  const GltfScene glb = read_gltf(d.path / "A" / "target_wrinkled.glb");
  ASSERT_EQ(glb.clips.size(), 1u);
  EXPECT_EQ(glb.clips[0].times.size(), 4u);  // 0.3 s at 10 fps
  EXPECT_NEAR(glb.clips[0].times.back(), 0.3, 1e-6);
  const TriMesh first = read_mesh(d.path / "A" / "target_wrinkled" / "000000.obj");
  ASSERT_EQ(glb.soup.positions.size(), first.n_vertices());
  double worst = 0;
  for (auto v : first.vertices()) worst = std::max(worst, (first.point(v) - glb.soup.positions[size_t(v.idx())]).norm());
  EXPECT_LT(worst, 1e-5) << "the GLB's mesh is not the first frame's OBJ";
  // The last frame is its morph target: the jaw open, as the face's own jawOpen opens it.
  const TriMesh last = read_mesh(d.path / "A" / "target_wrinkled" / "000003.obj");
  ASSERT_EQ(glb.morph_deltas.size(), 3u);
  double worst_last = 0, moved = 0;
  for (auto v : last.vertices()) {
    const auto expected = last.point(v) - first.point(v);
    worst_last = std::max(worst_last, (expected - glb.morph_deltas[2][size_t(v.idx())]).norm());
    moved = std::max(moved, expected.norm());
  }
  EXPECT_LT(worst_last, 1e-5);
  const Eigen::MatrixX3d jaw = rigged_procedural_face(fm).morph_deltas[0];
  EXPECT_GT(moved, 0.8 * jaw.rowwise().norm().maxCoeff()) << "the jaw did not open";

  // The animated wrinkle maps in the face's own UVs: a displacement EXR and a
  // 16-bit normal PNG per key, weights per frame, and how closely they give
  // the frames back.
  const auto maps = test::read_json(d.path / "A" / "metrics.json");
  const int keys = int(maps["wrinkle_maps_keys"].get<double>());
  ASSERT_GE(keys, 1);
  EXPECT_LT(maps["wrinkle_maps_relative"].get<double>(), 0.05) << maps;
  for (int k = 0; k < keys; ++k) {
    EXPECT_TRUE(fs::exists(d.path / "A" / "wrinkle_maps" / "displacement" / fmt::format("{:06d}.exr", k)));
    const DecodedImage normal = read_image_file(d.path / "A" / "wrinkle_maps" / "normal" / fmt::format("{:06d}.png", k));
    EXPECT_EQ(normal.bit_depth, 16);
    EXPECT_EQ(normal.channels, 3);
    EXPECT_EQ(normal.width, 512);
  }
  const std::string weights = test::read_text(d.path / "A" / "wrinkle_maps" / "weights.csv");
  EXPECT_EQ(std::count(weights.begin(), weights.end(), '\n'), 5) << weights;  // the header and 4 frames
}

// An ARKit CSV drives a glTF face's own morph targets (mesh.morph_animation,
// no learning needed): halfway through the take the face is its neutral plus
// half its jawOpen and half its browInnerUp, to the float precision the GLB
// holds; `use: own` on a take that moves none of its targets is an error
// naming what it moves and what the face has.
TEST(GltfRoute, AnArkitTakeDrivesAGlbFacesOwnTargetsExactly) {
  const test::TempDir d;
  const FaceModel fm = make_procedural_face({30});
  const GltfMorphMesh rig = rigged_procedural_face(fm);
  write_file(d, "face.glb", write_glb(rig));
  d.write("take.csv", "Timecode,BlendShapeCount,JawOpen,BrowInnerUp,MouthSmileLeft\n00:00:00:00.000,3,0,1,0\n00:00:01:00.000,3,1,0,0\n");
  d.write("tongue.csv", "Timecode,BlendShapeCount,TongueOut\n00:00:00:00.000,1,0\n00:00:01:00.000,1,1\n");
  d.write("g.yaml", R"(vars: {take: !path take.csv, use: auto}
nodes:
  face: {type: mesh.load, params: {file: !path face.glb, orient: false}}
  donor: {type: face.procedural, params: {rows: 24}}
  donor_animation: {type: face.expression_animation, in: {model: donor.model}}
  own: {type: mesh.morph_animation, in: {mesh: face.mesh, expressions: donor_animation.expressions}, params: {performance: "${take}", fps: 10, use: "${use}"}}
outputs:
  faces: {from: own.faces, file: faces.obj}
  own: {from: own.metrics}
)");
  const auto r = test::sh("run g.yaml --out A --cache c", d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  const auto m = test::read_json(d.path / "A" / "metrics.json");
  EXPECT_EQ(m["morph_own"], 1);
  EXPECT_EQ(m["morph_frames"], 11);
  EXPECT_EQ(m["morph_targets"], 3);
  const TriMesh half = read_mesh(d.path / "A" / "faces" / "000005.obj");
  ASSERT_EQ(half.n_vertices(), size_t(rig.V.rows()));
  double worst = 0;
  for (auto v : half.vertices()) {
    const Eigen::Vector3d expected = rig.V.row(v.idx()) + 0.5 * rig.morph_deltas[0].row(v.idx()) + 0.5 * rig.morph_deltas[1].row(v.idx());
    const auto p = half.point(v);
    worst = std::max(worst, (Eigen::Vector3d(p[0], p[1], p[2]) - expected).norm());
  }
  EXPECT_LT(worst, 1e-5);
  const auto bad = test::sh("run g.yaml --out B --cache c --set take=tongue.csv --set use=own", d.path);
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("the animation moves none of the face's 3 morph targets (it moves: tongueOut; the face has: "), std::string::npos) << bad.out;
}

// A scene of several meshes as exporters write a head (the face, an eye):
// each placed by its own node under a parent's transform, kept apart (no
// shared positions: two pieces), a skinned node read in its bind pose and
// a clip's node rotations named in warnings.
TEST(Gltf, SeveralMeshesArePlacedByTheirNodesAndSkinsAndNodeMotionAreWarnedAbout) {
  std::string bin;
  auto putf = [&](float v) { bin.append(reinterpret_cast<const char*>(&v), 4); };
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f, 0.f}) putf(v);  // one triangle, both meshes use it
  for (float v : {0.f, 1.f}) putf(v);                                     // clip times
  for (float v : {0.f, 0.f, 0.f, 1.f, 0.f, 0.f, 0.f, 1.f}) putf(v);       // two rotations (x, y, z, w)
  const nlohmann::json j = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"children", {1, 2}}, {"translation", {0, 0, 5}}},
                 {{"mesh", 0}, {"name", "face"}},
                 {{"mesh", 1}, {"name", "eye"}, {"translation", {3, 0, 0}}, {"skin", 0}},
                 {{"name", "joint"}}}},
      {"skins", {{{"joints", {3}}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}, {{"primitives", {{{"attributes", {{"POSITION", 0}}}}}}}}},
      {"buffers", {{{"byteLength", bin.size()}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                       {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 8}},
                       {{"buffer", 0}, {"byteOffset", 44}, {"byteLength", 32}}}},
      {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", 3}, {"type", "VEC3"}, {"min", {0, 0, 0}}, {"max", {1, 1, 0}}},
                     {{"bufferView", 1}, {"componentType", 5126}, {"count", 2}, {"type", "SCALAR"}, {"min", {0}}, {"max", {1}}},
                     {{"bufferView", 2}, {"componentType", 5126}, {"count", 2}, {"type", "VEC4"}}}},
  };
  nlohmann::json scene = j;
  scene["animations"] = nlohmann::json::parse(R"([{"samplers": [{"input": 1, "output": 2}],
                                                   "channels": [{"sampler": 0, "target": {"node": 2, "path": "rotation"}}]}])");
  const test::TempDir d;
  const GltfScene s = read_gltf(write_file(d, "head.glb", join_glb({scene.dump(), bin})));
  EXPECT_EQ(s.meshes, 2u);
  EXPECT_EQ(s.primitives, 2u);
  ASSERT_EQ(s.soup.positions.size(), 6u);
  EXPECT_EQ(s.welded, 0u);
  EXPECT_NEAR(s.soup.positions[0][2], 5, 1e-12);  // the face under its parent's translation
  EXPECT_NEAR(s.soup.positions[3][0], 0, 1e-12);  // the skinned eye in its bind pose: no node transform
  EXPECT_TRUE(s.clips.empty());                   // the clip moves a node, no morph weights
  std::string warnings;
  for (const auto& w : s.warnings) warnings += w + "\n";
  EXPECT_NE(warnings.find("1 skinned mesh node(s): skinning ignored"), std::string::npos) << warnings;
  EXPECT_NE(warnings.find("1 animation channel(s) move nodes"), std::string::npos) << warnings;
  // As one mesh: two pieces.
  MeshReadReport rep;
  MeshReadOptions o;
  o.orient = true;
  read_mesh(d.path / "head.glb", o, &rep);
  EXPECT_EQ(rep.components, 2u);
}
