// Deformation transfer (nodes/stages/transfer): analytic cases that must come out
// exact, reuse of one factorization, and the errors bad input must give.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "grid_mesh.h"
#include "nodes/stages/transfer/deformation_transfer.h"

using namespace furrow;

namespace {

using Grid = furrow::testing::GridMesh;

// The grid lifted into a smooth bump, so it is not planar.
Grid bumpy_grid(int n) {
  return furrow::testing::grid_mesh(n, [](double x, double y) {
    return 0.3 * std::exp(-8 * ((x - 0.5) * (x - 0.5) + (y - 0.4) * (y - 0.4)));
  });
}

double relative_error(const Eigen::MatrixX3d& got, const Eigen::MatrixX3d& want) {
  return (got - want).norm() / want.norm();
}

// A smooth non-affine deformation: bend around the y axis and twist.
Eigen::MatrixX3d bend(const Eigen::MatrixX3d& V) {
  Eigen::MatrixX3d out(V.rows(), 3);
  for (Eigen::Index i = 0; i < V.rows(); ++i) {
    const double x = V(i, 0), y = V(i, 1), z = V(i, 2), a = 0.9 * x, t = 0.4 * y;
    const double r = 1.0 + z;
    out.row(i) << r * std::sin(a), y + 0.1 * std::sin(3 * x), r * std::cos(a) - 1 + t * x;
  }
  return out;
}

}  // namespace

TEST(DeformationTransfer, IdentityTransformsReturnTheTargetUnchanged) {
  const Grid g = bumpy_grid(12);
  const DeformationTransfer dt(g.F, g.V);
  const TriangleTransforms identity(size_t(g.F.rows()), Eigen::Matrix3d::Identity());
  const Eigen::MatrixX3d out = dt.solve(identity, g.V.row(0));
  EXPECT_LT(relative_error(out, g.V), 1e-9);
}

// A mesh in two pieces (a face and an eyeball, a scan and a stray shell):
// each piece has a translation of its own, so each gets a pin. With only
// vertex 0 pinned, the second piece's translation was free and the system
// singular (a skull shell behind a face drifted 4 cm on average under a jaw).
// Identity transforms keep both pieces where they are; a piece's pin holds
// it when the other moves.
TEST(DeformationTransfer, EveryPieceIsPinnedAndStaysWhereItIs) {
  const Grid a = bumpy_grid(8), b = bumpy_grid(6);
  Eigen::MatrixX3i F(a.F.rows() + b.F.rows(), 3);
  Eigen::MatrixX3d V(a.V.rows() + b.V.rows(), 3);
  F << a.F, (b.F.array() + int(a.V.rows())).matrix();
  V << a.V, (b.V.rowwise() + Eigen::RowVector3d(3, 0, 0));
  const DeformationTransfer dt(F, V);
  ASSERT_EQ(dt.pinned().size(), 2u);
  EXPECT_EQ(dt.pinned()[0], 0);
  EXPECT_EQ(dt.pinned()[1], int(a.V.rows()));
  const TriangleTransforms identity(size_t(F.rows()), Eigen::Matrix3d::Identity());
  Eigen::MatrixX3d pins(2, 3);
  pins << V.row(0), V.row(a.V.rows());
  EXPECT_LT(relative_error(dt.solve(identity, pins), V), 1e-9);
  // The first piece scaled by 1.5 about its pin; the second keeps its shape and place.
  TriangleTransforms grow = identity;
  for (Eigen::Index t = 0; t < a.F.rows(); ++t) grow[size_t(t)] *= 1.5;
  const Eigen::MatrixX3d out = dt.solve(grow, pins);
  EXPECT_LT(relative_error(out.bottomRows(b.V.rows()), V.bottomRows(b.V.rows())), 1e-9);
  EXPECT_LT(relative_error(out.topRows(a.V.rows()), ((a.V.rowwise() - a.V.row(0)) * 1.5).rowwise() + a.V.row(0)), 1e-9);
}

TEST(DeformationTransfer, AGlobalAffineMapIsReproducedExactly) {
  const Grid g = bumpy_grid(10);
  Eigen::Matrix3d A;
  A << 1.2, 0.3, -0.1, -0.2, 0.9, 0.25, 0.1, -0.15, 1.1;
  const Eigen::MatrixX3d want = g.V * A.transpose();
  // Measured from the deformed mesh, as a source gives them: in-plane each
  // is A exactly (Sumner's normal column scales differently).
  const TriangleTransforms q = deformation_gradients(g.F, g.V, want);
  const Eigen::Vector3d e1 = (g.V.row(g.F(7, 1)) - g.V.row(g.F(7, 0))).transpose();
  EXPECT_LT((q[7] * e1 - A * e1).norm(), 1e-12);
  const DeformationTransfer dt(g.F, g.V, {0, 57});
  Eigen::MatrixX3d pins(2, 3);
  pins << want.row(0), want.row(57);
  EXPECT_LT(relative_error(dt.solve(q, pins), want), 1e-9);
}

TEST(DeformationTransfer, SameTopologyTransferReproducesTheSourceDeformation) {
  const Grid g = bumpy_grid(14);
  const Eigen::MatrixX3d posed = bend(g.V);
  const DeformationTransfer dt(g.F, g.V, {5});
  const Eigen::MatrixX3d out = dt.solve(deformation_gradients(g.F, g.V, posed), posed.row(5));
  EXPECT_LT(relative_error(out, posed), 1e-9);
}

TEST(DeformationTransfer, OneFactorizationServesEveryRightHandSide) {
  const Grid g = bumpy_grid(9);
  const DeformationTransfer reused(g.F, g.V);
  const Eigen::MatrixX3d p1 = bend(g.V), p2 = bend(p1);
  const auto q1 = deformation_gradients(g.F, g.V, p1), q2 = deformation_gradients(g.F, g.V, p2);
  const Eigen::MatrixX3d a1 = reused.solve(q1, p1.row(0)), a2 = reused.solve(q2, p2.row(0));
  const DeformationTransfer fresh(g.F, g.V);
  EXPECT_EQ(a2, fresh.solve(q2, p2.row(0)));  // bit-identical: no state carried between solves
  EXPECT_EQ(a1, reused.solve(q1, p1.row(0)));
  EXPECT_GT((a1 - a2).norm(), 0.1);
}

TEST(DeformationTransfer, ACorrespondenceMapsTargetTrianglesToSourceTransforms) {
  const Grid g = bumpy_grid(8);
  Eigen::Matrix3d S = Eigen::Matrix3d::Identity();
  S(0, 0) = 2;  // stretch along x
  // Two source transforms; every target triangle names the second.
  const TriangleTransforms source = {Eigen::Matrix3d::Identity(), S};
  const std::vector<int> to_second(size_t(g.F.rows()), 1);
  const DeformationTransfer dt(g.F, g.V);
  const Eigen::MatrixX3d out = dt.solve(source, g.V.row(0), to_second);
  // In-plane the stretch is exact; off-plane (the bump) only approximately,
  // since S acts on Sumner's normal too.
  const double width = out.col(0).maxCoeff() - out.col(0).minCoeff();
  EXPECT_NEAR(width, 2.0, 0.05);
  EXPECT_NEAR(out.col(1).maxCoeff() - out.col(1).minCoeff(), 1.0, 0.05);
}

TEST(DeformationTransfer, BadInputNamesWhatIsWrong) {
  Grid g = bumpy_grid(5);
  g.V.row(g.F(3, 1)) = g.V.row(g.F(3, 0));  // collapse triangle 3
  try {
    DeformationTransfer dt(g.F, g.V);
    FAIL() << "a degenerate triangle was accepted";
  } catch (const DegenerateTriangle& e) {
    EXPECT_TRUE(e.triangle == 3 || std::string(e.what()).find("degenerate") != std::string::npos) << e.what();
  }
  const Grid ok = bumpy_grid(5);
  EXPECT_THROW(DeformationTransfer(ok.F, ok.V, {25}), std::invalid_argument);  // out of range
  EXPECT_THROW(DeformationTransfer(ok.F, ok.V, {2, 2}), std::invalid_argument);
  const DeformationTransfer dt(ok.F, ok.V);
  const TriangleTransforms q(size_t(ok.F.rows()), Eigen::Matrix3d::Identity());
  EXPECT_THROW(dt.solve(TriangleTransforms(3, Eigen::Matrix3d::Identity()), ok.V.row(0)), std::invalid_argument);
  EXPECT_THROW(dt.solve(q, ok.V.topRows(2)), std::invalid_argument);
  EXPECT_THROW(dt.solve(q, ok.V.row(0), std::vector<int>(size_t(ok.F.rows()), 99)), std::invalid_argument);
  Eigen::MatrixX3i bad = ok.F;
  bad(0, 2) = 1000;
  EXPECT_THROW(DeformationTransfer(bad, ok.V), std::invalid_argument);
  EXPECT_THROW(deformation_gradients(ok.F, ok.V, ok.V.topRows(4)), std::invalid_argument);
}

// Eq. 15 against Eq. 14 on a jittery sequence: the source's transforms carry
// independent per-frame noise; the temporal term must lower the
// frame-to-frame change of the result, and λ = 0 must be Eq. 14 exactly.
TEST(TemporalTransfer, TheTemporalTermLowersFrameToFrameJitter) {
  const Grid g = bumpy_grid(10);
  const DeformationTransfer dt(g.F, g.V);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0, 0.05);
  std::vector<TriangleTransforms> frames;
  for (int t = 0; t < 12; ++t) {
    TriangleTransforms q(size_t(g.F.rows()));
    for (auto& m : q) {
      m = Eigen::Matrix3d::Identity();
      m(0, 0) += 0.02 * t;  // a slow stretch...
      for (int k = 0; k < 9; ++k) m(k / 3, k % 3) += noise(rng);  // ...with jitter
    }
    frames.push_back(q);
  }
  auto jitter = [&](double lambda) {
    TriangleTransforms previous;
    Eigen::MatrixX3d last;
    double sum = 0;
    for (size_t t = 0; t < frames.size(); ++t) {
      const Eigen::MatrixX3d x = dt.solve(temporally_blended(frames[t], previous, lambda), g.V.row(0));
      previous = deformation_gradients(g.F, g.V, x);
      if (t) sum += (x - last).norm();
      last = x;
    }
    return sum;
  };
  const double eq14 = jitter(0), eq15 = jitter(0.2);
  EXPECT_LT(eq15, 0.9 * eq14) << "Eq. 14 " << eq14 << ", Eq. 15 " << eq15;
  const TriangleTransforms some = frames[3];
  EXPECT_EQ(dt.solve(temporally_blended(some, frames[2], 0), g.V.row(0)), dt.solve(some, g.V.row(0)));
  EXPECT_THROW(temporally_blended(some, TriangleTransforms(2), 0.2), std::invalid_argument);
  EXPECT_THROW(temporally_blended(some, frames[2], -1), std::invalid_argument);
}
