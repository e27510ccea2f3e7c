// Tensorization in the vertex domain: how much of a true wrinkle's depth
// survives vertex -> UV map -> vertex, rasterized and fitted, and that the
// learning graphs' map size keeps enough of it.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <array>
#include <iostream>
#include <map>

#include "nodes/stages/face_model/procedural_face.h"
#include "base/geometry/kept_depth.h"
#include "nodes/stages/tensorize/key_wrinkles.h"
#include "nodes/stages/tensorize/normal_map.h"
#include "nodes/stages/tensorize/static_skin.h"
#include "nodes/stages/tensorize/uv_fit.h"
#include "nodes/stages/tensorize/uv_map.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"
#include "base/geometry/mesh_arrays.h"
#include "grid_mesh.h"
#include "test_support.h"

using namespace furrow;
namespace fs = std::filesystem;

namespace {

// The true wrinkles of the default procedural face (the demo's and the
// learning graphs' reference) for the four expression groups of the paper's
// figures: forehead lines, glabellar lines, crow's feet, nasolabial folds.
struct WrinkledFace {
  FaceModel model = make_procedural_face();
  std::vector<Eigen::VectorXd> wrinkles;
  WrinkledFace() {
    const Eigen::VectorXd w_id = Eigen::VectorXd::Zero(model.n_identity_modes());
    const Eigen::MatrixX3d neutral = identity_face(model, w_id);
    for (const std::vector<std::string>& specs :
         {std::vector<std::string>{"browInnerUp_L", "browInnerUp_R", "browOuterUp_L", "browOuterUp_R"},
          {"browDown_L", "browDown_R"},
          {"eyeSquint_L", "eyeSquint_R", "cheekSquint_L", "cheekSquint_R"},
          {"mouthSmile_L", "mouthSmile_R"}})
      wrinkles.push_back(strain_wrinkles(model.neutral, neutral, expression_face(model, w_id, expression_weights(model, specs)),
                                         WrinkleParams{}));
  }
};

const WrinkledFace& wrinkled_face() {
  static const WrinkledFace f;
  return f;
}

KeptDepth rasterized_round_trip(const TriMesh& mesh, int size, const std::vector<Eigen::VectorXd>& fields) {
  const UvRaster r = rasterize_uv(mesh, size, size);
  KeptDepthSum s;
  for (const auto& d : fields) s.add(sample_map(mesh, values_to_map(r, d), size, size), d);
  return s.result();
}

KeptDepth fitted_round_trip(const TriMesh& mesh, int size, const std::vector<Eigen::VectorXd>& fields) {
  const UvFit fit(mesh, size);
  KeptDepthSum s;
  for (const auto& d : fields) s.add(sample_map(mesh, fit.encode(d), size, size), d);
  return s.result();
}

// map_size in a graph file's vars.
int graph_map_size(const std::string& graph) {
  const YAML::Node g = YAML::LoadFile((fs::path(FURROW_SOURCE_DIR) / "graphs" / graph).string());
  return g["vars"]["map_size"].as<int>();
}

}  // namespace

TEST(KeptDepth, IsTheSlopeThroughTheOriginAndTheRmsOfTheDifference) {
  Eigen::VectorXd t(4), e(4);
  t << 1, -2, 0, 3;
  EXPECT_NEAR(kept_depth(0.5 * t, t).kept, 0.5, 1e-15);
  EXPECT_NEAR(kept_depth(0.5 * t, t).rms, 0.5 * std::sqrt(t.squaredNorm() / 4), 1e-15);
  e << 0, 0, 7, 0;  // orthogonal to the truth: keeps nothing of it
  EXPECT_NEAR(kept_depth(e, t).kept, 0, 1e-15);
  // Over several fields: one fit, weighted by each field's energy.
  KeptDepthSum s;
  s.add(t, t), s.add(Eigen::VectorXd::Zero(4), 3 * t);
  EXPECT_NEAR(s.result().kept, 1.0 / 10.0, 1e-15);
  EXPECT_THROW(s.add(t, Eigen::VectorXd(3)), std::invalid_argument);
}

TEST(Tensorize, FittedMapsReproduceWhatTheVerticesSayWhereTexelsOutnumberThem) {
  // A 4 × 4-vertex grid at 64²: ~300 texels per vertex, so any values can be
  // met exactly at the vertices, however rough (here: a checkerboard).
  TriMesh m;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) m.add_vertex(TriMesh::Point(x, y, 0));
  m.request_halfedge_texcoords2D();
  for (int y = 0; y < 3; ++y)
    for (int x = 0; x < 3; ++x) {
      auto v = [&](int a, int b) { return TriMesh::VertexHandle(b * 4 + a); };
      for (auto f : {m.add_face(v(x, y), v(x + 1, y), v(x + 1, y + 1)), m.add_face(v(x, y), v(x + 1, y + 1), v(x, y + 1))})
        for (auto he : m.fh_range(f)) {
          auto p = m.point(m.to_vertex_handle(he));
          m.set_texcoord2D(he, TriMesh::TexCoord2D(0.1 + 0.8 * p[0] / 3, 0.1 + 0.8 * p[1] / 3));
        }
    }
  Eigen::VectorXd d(16);
  for (int i = 0; i < 16; ++i) d[i] = ((i % 4 + i / 4) % 2 ? 1.0 : -1.0) + 0.1 * i;
  const UvFit fit(m, 64);
  const Eigen::VectorXd back = sample_map(m, fit.encode(d), 64, 64);
  EXPECT_LT((back - d).cwiseAbs().maxCoeff(), 1e-3);
  // Far from the vertices the fit is the rasterized map: the prior decides.
  const std::vector<float> raster = values_to_map(fit.raster(), d), fitted = fit.encode(d);
  const size_t centre = size_t(32) * 64 + 32;  // between vertices
  EXPECT_NEAR(fitted[centre], raster[centre], 1e-3);
  EXPECT_THROW(fit.encode(Eigen::VectorXd(3)), std::invalid_argument);
}

TEST(Tensorize, FittedRoundTripKeepsMoreOfTheTrueFurrowsThanRasterizingAtEverySize) {
  const WrinkledFace& f = wrinkled_face();
  for (int size : {64, 128, 256}) {
    const KeptDepth raster = rasterized_round_trip(f.model.neutral, size, f.wrinkles);
    const KeptDepth fitted = fitted_round_trip(f.model.neutral, size, f.wrinkles);
    std::cout << size << "²: kept " << raster.kept << " rasterized, " << fitted.kept << " fitted; rms " << raster.rms << " / "
              << fitted.rms << " of " << fitted.truth_rms << " cm\n";
    EXPECT_GT(fitted.kept, raster.kept) << size;
    EXPECT_LT(fitted.rms, raster.rms) << size;
  }
}

TEST(Tensorize, TheLearningGraphsMapSizeKeepsTheFurrowsDepth) {
  // One map size for every learning graph, and at it the round trip keeps
  // at least 0.84 of the true furrows' depth (the bar: what 256²
  // kept when maps were rasterized).
  const int size = graph_map_size("lib/learn.yaml");
  for (const char* g : {"train.yaml", "demo.yaml", "dataset.yaml", "ablation-loss.yaml"}) EXPECT_EQ(graph_map_size(g), size) << g;
  const KeptDepth k = fitted_round_trip(wrinkled_face().model.neutral, size, wrinkled_face().wrinkles);
  EXPECT_GE(k.kept, 0.84) << size << "²";
  EXPECT_LT(k.rms, 0.5 * k.truth_rms) << size << "²";
}

// Animated wrinkle maps (key_wrinkles.h): an animation that blends the four
// expression groups' true wrinkles is four keys, the frames' weights
// exactly its blend; baked into 256² maps and blended back at the vertices
// by those weights, every frame's wrinkles come back within 5% RMS.
TEST(AnimatedWrinkleMaps, FourBlendedExpressionsAreFourKeysAndTheirMapsReproduceEveryFrame) {
  const WrinkledFace& face = wrinkled_face();
  const Eigen::Index V = face.wrinkles[0].size();
  const int frames = 12;
  Eigen::MatrixXd blend(frames, 4), D(V, frames);
  for (int f = 0; f < frames; ++f) {
    for (int e = 0; e < 4; ++e) blend(f, e) = std::max(0.0, std::sin(0.7 * f + 1.3 * e));  // each group rises and falls in turn
    D.col(f).setZero();
    for (int e = 0; e < 4; ++e) D.col(f) += blend(f, e) * face.wrinkles[size_t(e)];
  }
  const KeyWrinkles k = choose_key_wrinkles(D, 6, 1e-6);
  ASSERT_EQ(k.keys.size(), 4u);
  EXPECT_LT(k.relative_rms, 1e-9);
  Eigen::MatrixXd K(V, 4);
  for (int j = 0; j < 4; ++j) K.col(j) = D.col(k.keys[size_t(j)]);
  EXPECT_LT((K * k.weights.transpose() - D).norm(), 1e-9 * D.norm());
  // Fewer keys allowed: the best of them, and the error says what is left.
  const KeyWrinkles two = choose_key_wrinkles(D, 2, 0);
  EXPECT_EQ(two.keys.size(), 2u);
  EXPECT_GT(two.relative_rms, 0.05);
  // Baked and blended back.
  const UvFit fit(face.model.neutral, 256);
  Eigen::MatrixXd sampled(V, 4);
  for (int j = 0; j < 4; ++j) sampled.col(j) = sample_map(face.model.neutral, fit.encode(K.col(j)), 256, 256);
  const Eigen::MatrixXd back = sampled * k.weights.transpose();
  for (int f = 0; f < frames; ++f)
    if (D.col(f).norm() > 0) EXPECT_LT((back.col(f) - D.col(f)).norm() / D.col(f).norm(), 0.05) << "frame " << f;
  EXPECT_THROW(choose_key_wrinkles(D, 0, 0), std::invalid_argument);
}

// The tangent-space normal map of a displacement that rises linearly along u
// on a flat square whose UVs are its (x, y) scaled by 2: a unit of length
// spans two of u, so the slope along the surface is 2a and
// n = normalize(-2a, 0, 1) everywhere inside.
TEST(AnimatedWrinkleMaps, TheNormalMapOfARampIsTheRampsTiltInTangentSpace) {
  TriMesh m;
  m.request_halfedge_texcoords2D();
  const TriMesh::VertexHandle v[4] = {m.add_vertex({0, 0, 0}), m.add_vertex({0.5, 0, 0}), m.add_vertex({0.5, 0.5, 0}), m.add_vertex({0, 0.5, 0})};
  for (const auto& tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
    const auto f = m.add_face(v[tri[0]], v[tri[1]], v[tri[2]]);
    for (auto h : m.fh_range(f)) {
      const auto p = m.point(m.to_vertex_handle(h));
      m.set_texcoord2D(h, {2 * p[0], 2 * p[1]});
    }
  }
  const int size = 64;
  const UvRaster r = rasterize_uv(m, size, size);
  const double a = 0.3;
  std::vector<float> h(size_t(size) * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) h[size_t(y) * size + size_t(x)] = float(a * (x + 0.5) / size);  // a·u
  const std::vector<float> n = tangent_normal_map(m, r, h);
  const Eigen::Vector3d expected = Eigen::Vector3d(-2 * a, 0, 1).normalized();
  for (int y = 2; y < size - 2; ++y)
    for (int x = 2; x < size - 2; ++x) {
      const size_t i = size_t(y) * size + size_t(x);
      ASSERT_GE(r.triangle[i], 0);
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(n[3 * i + size_t(c)], 0.5 * (expected[c] + 1), 1e-5) << x << "," << y;
    }
}

// Static skin on a flat sheet whose UVs are its x, y: the frame's map is 1
// and the neutral's 0. Compressing the left half by 10% keeps the frame's
// map there and the neutral's on the right (where nothing deforms); a rigid
// motion of the whole sheet keeps the neutral's everywhere; strain_to 0 the
// frame's everywhere.
TEST(StaticSkin, TheNeutralsMapWhereTheFaceDoesNotDeformTheFramesWhereItDoes) {
  const auto g = furrow::testing::grid_mesh(21);
  Eigen::MatrixXd uv(g.F.rows(), 6);
  for (Eigen::Index f = 0; f < g.F.rows(); ++f)
    for (int k = 0; k < 3; ++k) uv(f, 2 * k) = g.V(g.F(f, k), 0), uv(f, 2 * k + 1) = g.V(g.F(f, k), 1);
  const TriMesh sheet = mesh_from_arrays(g.F, g.V, uv);
  const int n = 64;
  const std::vector<float> frame_map(size_t(n * n), 1.f), neutral_map(size_t(n * n), 0.f);
  const auto u_of = [&](size_t t) { return (double(t % size_t(n)) + 0.5) / n; };

  Eigen::MatrixX3d half = g.V;
  for (Eigen::Index v = 0; v < half.rows(); ++v)
    if (g.V(v, 0) < 0.5) half(v, 0) = 0.5 - 0.9 * (0.5 - g.V(v, 0));
  const StaticSkin s = keep_static_skin(sheet, half, frame_map, neutral_map, n, n, {});
  int left = 0, right = 0;
  for (size_t t = 0; t < s.map.size(); ++t) {
    if (u_of(t) < 0.4) {
      EXPECT_FLOAT_EQ(s.map[t], 1.f) << t;
      ++left;
    }
    if (u_of(t) > 0.6) {
      EXPECT_FLOAT_EQ(s.map[t], 0.f) << t;
      ++right;
    }
  }
  EXPECT_GT(left, 1000);
  EXPECT_GT(right, 1000);

  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Eigen::MatrixX3d rigid = (g.V * R.transpose()).rowwise() + Eigen::RowVector3d(1, 2, 3);
  for (float value : keep_static_skin(sheet, rigid, frame_map, neutral_map, n, n, {}).map) EXPECT_NEAR(value, 0.f, 1e-6);
  StaticSkinOptions paper;
  paper.strain_to = 0;
  for (float value : keep_static_skin(sheet, half, frame_map, neutral_map, n, n, paper).map) EXPECT_FLOAT_EQ(value, 1.f);

  StaticSkinOptions backwards;
  backwards.strain_from = 0.05, backwards.strain_to = 0.01;
  EXPECT_THROW(static_skin_gate(Eigen::VectorXd::Zero(3), backwards), std::invalid_argument);
  EXPECT_THROW(keep_static_skin(sheet, half.topRows(4), frame_map, neutral_map, n, n, {}), std::invalid_argument);
}
