// Tensorization in the vertex domain: how much of a true wrinkle's depth
// survives vertex -> UV map -> vertex, rasterized and fitted, and that the
// learning graphs' map size keeps enough of it.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <iostream>
#include <map>

#include "nodes/face_model/procedural_face.h"
#include "nodes/tensorize/kept_depth.h"
#include "nodes/tensorize/uv_fit.h"
#include "nodes/tensorize/uv_map.h"
#include "nodes/wrinkles/strain_wrinkles.h"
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
