// Adaptive Loop subdivision (nodes/stages/subdivision): conforming and manifold
// results, growth only where flagged, interpolated UVs, Loop's rules where
// refined, one topology for a whole animation, and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "grid_mesh.h"
#include "nodes/stages/subdivision/adaptive_loop.h"

using namespace furrow;

namespace {

struct Grid {
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d V;
  Eigen::MatrixXd uv;  // per corner
};

// The flat test grid with UV = (x, y) at every corner.
Grid grid(int n) {
  const furrow::testing::GridMesh m = furrow::testing::grid_mesh(n);
  Grid g{m.F, m.V, Eigen::MatrixXd(m.F.rows(), 6)};
  for (Eigen::Index t = 0; t < g.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) g.uv(t, 2 * k) = g.V(g.F(t, k), 0), g.uv(t, 2 * k + 1) = g.V(g.F(t, k), 1);
  return g;
}

// Displacement 1 inside a disc, 0 outside.
Eigen::MatrixXd disc(const Eigen::MatrixX3d& V, double cx, double cy, double r) {
  Eigen::MatrixXd d(V.rows(), 1);
  for (Eigen::Index i = 0; i < V.rows(); ++i) d(i, 0) = std::hypot(V(i, 0) - cx, V(i, 1) - cy) < r ? 1.0 : 0.0;
  return d;
}

// Conforming and manifold: every edge is in one or two triangles, and those in
// one lie on the square's boundary (a T-junction leaves an interior edge in one).
void expect_conforming(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V) {
  std::map<std::pair<int, int>, int> count;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = F(t, k), b = F(t, (k + 1) % 3);
      if (a > b) std::swap(a, b);
      ++count[{a, b}];
    }
  auto on_border = [&](int v) {
    const double x = V(v, 0), y = V(v, 1);
    return std::abs(x) < 1e-12 || std::abs(x - 1) < 1e-12 || std::abs(y) < 1e-12 || std::abs(y - 1) < 1e-12;
  };
  for (auto& [e, n] : count) {
    ASSERT_LE(n, 2) << "edge " << e.first << "-" << e.second;
    if (n == 1) {
      ASSERT_TRUE(on_border(e.first) && on_border(e.second)) << "T-junction at edge " << e.first << "-" << e.second;
    }
  }
  for (Eigen::Index t = 0; t < F.rows(); ++t) {  // no degenerate or flipped triangles in the plane
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    ASSERT_GT((b - a).cross(c - a).z(), 1e-9) << "triangle " << t;
  }
}

}  // namespace

TEST(AdaptiveLoop, RefinesOnlyTheFlaggedRegionAndStaysConforming) {
  const Grid g = grid(17);
  AdaptiveLoopOptions o;
  o.epsilon = 0.5, o.levels = 3, o.rule = "all";
  const SubdivisionPlan plan = plan_adaptive_loop(g.F, g.uv, disc(g.V, 0.5, 0.5, 0.2), o);
  const Eigen::MatrixX3d V = plan.loop * g.V;
  expect_conforming(plan.F, V);
  ASSERT_EQ(plan.refined_per_level.size(), 3u);
  EXPECT_GT(plan.F.rows(), g.F.rows() + 3 * plan.refined_per_level[0]);
  // Far from the disc nothing changed: the same triangles on the same, unmoved vertices.
  int far_before = 0, far_after = 0;
  auto far = [](const Eigen::Vector3d& c) { return std::hypot(c.x() - 0.5, c.y() - 0.5) > 0.45; };
  for (Eigen::Index t = 0; t < g.F.rows(); ++t)
    far_before += far((g.V.row(g.F(t, 0)) + g.V.row(g.F(t, 1)) + g.V.row(g.F(t, 2))).transpose() / 3);
  for (Eigen::Index t = 0; t < plan.F.rows(); ++t)
    far_after += far((V.row(plan.F(t, 0)) + V.row(plan.F(t, 1)) + V.row(plan.F(t, 2))).transpose() / 3);
  EXPECT_EQ(far_before, far_after);
  for (Eigen::Index v = 0; v < g.V.rows(); ++v) {
    if (far(g.V.row(v).transpose())) {
      EXPECT_EQ(V.row(v), g.V.row(v));
    }
  }
  // Inside, edges shrank to about 1/8 of the input's.
  double shortest = 1e9;
  for (Eigen::Index t = 0; t < plan.F.rows(); ++t) shortest = std::min(shortest, (V.row(plan.F(t, 0)) - V.row(plan.F(t, 1))).norm());
  EXPECT_LT(shortest, 1.0 / 16 / 6);
}

TEST(AdaptiveLoop, UvsAndDataInterpolateLinearly) {
  const Grid g = grid(9);
  AdaptiveLoopOptions o;
  o.epsilon = 0.5, o.levels = 2, o.rule = "max";
  const SubdivisionPlan plan = plan_adaptive_loop(g.F, g.uv, disc(g.V, 0.4, 0.6, 0.25), o);
  const Eigen::MatrixXd lin = plan.linear * g.V;  // UV = (x, y) on the input, so on every corner too
  for (Eigen::Index t = 0; t < plan.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      ASSERT_NEAR(plan.corner_uv(t, 2 * k), lin(plan.F(t, k), 0), 1e-12);
      ASSERT_NEAR(plan.corner_uv(t, 2 * k + 1), lin(plan.F(t, k), 1), 1e-12);
    }
  // Rows of both stencils sum to one (affine combinations).
  const Eigen::VectorXd ones = Eigen::VectorXd::Ones(g.V.rows());
  EXPECT_LT(((plan.loop * ones).array() - 1).abs().maxCoeff(), 1e-12);
  EXPECT_LT(((plan.linear * ones).array() - 1).abs().maxCoeff(), 1e-12);
}

TEST(AdaptiveLoop, UniformLevelFollowsLoopsMasks) {
  const Grid g = grid(6);
  AdaptiveLoopOptions o;
  o.epsilon = 0, o.levels = 1;
  Eigen::MatrixXd all = Eigen::MatrixXd::Ones(g.V.rows(), 1);
  const SubdivisionPlan plan = plan_adaptive_loop(g.F, {}, all, o);
  EXPECT_EQ(plan.F.rows(), 4 * g.F.rows());
  // Vertices: input + one per edge (Euler: E = V + F - 1 for a disc).
  EXPECT_EQ(plan.vertices(), g.V.rows() + (g.V.rows() + g.F.rows() - 1));
  // An interior vertex of valence n moves to (1 - nβ)v + βΣ neighbours.
  const int center = 2 * 6 + 2;
  std::vector<int> ring;
  for (Eigen::Index t = 0; t < g.F.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      if (g.F(t, k) != center) continue;
      for (int j = 1; j < 3; ++j) ring.push_back(g.F(t, (k + j) % 3));
    }
  std::sort(ring.begin(), ring.end());
  ring.erase(std::unique(ring.begin(), ring.end()), ring.end());
  const double n = double(ring.size()), c = 3.0 / 8 + 0.25 * std::cos(2 * M_PI / n), beta = (5.0 / 8 - c * c) / n;
  EXPECT_NEAR(plan.loop.coeff(center, center), 1 - n * beta, 1e-12);
  for (int w : ring) EXPECT_NEAR(plan.loop.coeff(center, w), beta, 1e-12);
  // A boundary vertex: 3/4 itself, 1/8 each boundary neighbour.
  EXPECT_NEAR(plan.loop.coeff(2, 2), 0.75, 1e-12);
  EXPECT_NEAR(plan.loop.coeff(2, 1), 0.125, 1e-12);
}

TEST(AdaptiveLoop, AnAnimationGetsTheUnionOfItsFramesDecisions) {
  const Grid g = grid(13);
  AdaptiveLoopOptions o;
  o.epsilon = 0.5, o.levels = 1, o.rule = "all";
  Eigen::MatrixXd frames(g.V.rows(), 2);
  frames.col(0) = disc(g.V, 0.25, 0.25, 0.15);
  frames.col(1) = disc(g.V, 0.75, 0.75, 0.15);
  const SubdivisionPlan both = plan_adaptive_loop(g.F, {}, frames, o);
  const SubdivisionPlan first = plan_adaptive_loop(g.F, {}, frames.col(0), o);
  const SubdivisionPlan second = plan_adaptive_loop(g.F, {}, frames.col(1), o);
  EXPECT_EQ(both.flagged_per_level[0], first.flagged_per_level[0] + second.flagged_per_level[0]);
  EXPECT_GT(both.F.rows(), std::max(first.F.rows(), second.F.rows()));
  // One plan, so every frame's refined mesh has the same triangles.
  expect_conforming(both.F, both.loop * g.V);
  expect_conforming(both.F, both.loop * (g.V * 1.0));
}

TEST(AdaptiveLoop, BadInputNamesWhatIsWrong) {
  const Grid g = grid(4);
  AdaptiveLoopOptions o;
  const Eigen::MatrixXd d = Eigen::MatrixXd::Zero(g.V.rows(), 1);
  o.rule = "min";
  EXPECT_THROW(plan_adaptive_loop(g.F, {}, d, o), std::invalid_argument);
  o = {};
  o.epsilon = -1;
  EXPECT_THROW(plan_adaptive_loop(g.F, {}, d, o), std::invalid_argument);
  o = {};
  EXPECT_THROW(plan_adaptive_loop(g.F, {}, Eigen::MatrixXd::Zero(3, 1), o), std::invalid_argument);  // too few rows
  EXPECT_THROW(plan_adaptive_loop(g.F, Eigen::MatrixXd::Zero(2, 6), d, o), std::invalid_argument);  // UV rows
  Eigen::MatrixX3i nm(3, 3);  // three triangles on edge 0-1
  nm << 0, 1, 2, 1, 0, 3, 0, 1, 4;
  o.epsilon = 0;
  try {
    plan_adaptive_loop(nm, {}, Eigen::MatrixXd::Ones(5, 1), o);
    FAIL() << "a non-manifold edge was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("non-manifold"), std::string::npos) << e.what();
  }
}
