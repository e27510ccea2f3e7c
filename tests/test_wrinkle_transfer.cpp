// Wrinkle transfer (Eq. 14, 15) from a procedural reference onto a target
// face of another resolution and identity: a known displacement field on the
// reference must arrive on the target along its normals, and Eq. 15 must
// lower frame-to-frame jitter against Eq. 14.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <random>

#include "face_arrays.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "base/geometry/surface_low_pass.h"
#include "base/geometry/surface_strain.h"
#include "base/geometry/vertex_normals.h"
#include "nodes/stages/transfer/wrinkle_sequence.h"
#include "nodes/stages/transfer/realtime_wrinkles.h"
#include "base/geometry/mesh_arrays.h"
#include "grid_mesh.h"
#include "nodes/stages/transfer/wrinkle_transfer.h"

using namespace furrow;
using furrow::testing::faces_of;

namespace {

struct Scene {
  FaceModel ref = make_procedural_face({60}), tgt = make_procedural_face({90});
  Eigen::MatrixX3i rF = faces_of(ref.neutral), tF = faces_of(tgt.neutral);
  Eigen::VectorXd w_tgt = Eigen::VectorXd::Zero(tgt.n_identity_modes()), w_ref = Eigen::VectorXd::Zero(ref.n_identity_modes());
  std::vector<std::pair<int, int>> markers;
  Scene() {
    for (Eigen::Index k = 0; k < w_tgt.size(); ++k) w_tgt[k] = 0.6 * std::sin(2.1 * double(k) + 1);
    for (size_t k = 0; k < ref.landmarks.size(); ++k) markers.push_back({tgt.landmarks[k], ref.landmarks[k]});
  }
  // Forehead ripples on the reference: 2 cm wavelength, 0.05 cm deep.
  Eigen::VectorXd ripples(const Eigen::MatrixX3d& neutral, double scale) const {
    Eigen::VectorXd d(neutral.rows());
    for (Eigen::Index i = 0; i < d.size(); ++i) {
      const double y = neutral(i, 1), x = neutral(i, 0);
      const double region = std::exp(-std::pow((y - 6.5) / 1.8, 2) - std::pow(x / 4.5, 2));
      d[i] = scale * 0.05 * region * std::cos(2 * M_PI * y / 2.0);
    }
    return d;
  }
};

std::string fmt_weight(const std::string& name, double w) { return name + "=" + std::to_string(w); }

}  // namespace

TEST(WrinkleTransfer, AKnownDisplacementArrivesOnTheTargetAlongItsNormals) {
  const Scene s;
  const Eigen::MatrixX3d ref_n = identity_face(s.ref, s.w_ref), tgt_n = identity_face(s.tgt, s.w_tgt);
  const WrinkleTransfer wt(s.tF, tgt_n, s.rF, ref_n, s.markers);
  const Eigen::VectorXd w_exp = expression_weights(s.ref, {"browInnerUp_L=0.7", "browInnerUp_R=0.7"});
  const Eigen::MatrixX3d ref_e = expression_face(s.ref, s.w_ref, w_exp), tgt_e = expression_face(s.tgt, s.w_tgt, w_exp);
  const Eigen::VectorXd d = s.ripples(ref_n, 1);
  const Eigen::MatrixX3d ref_ew = ref_e + (vertex_normals(s.rF, ref_e).array().colwise() * d.array()).matrix();
  const Eigen::MatrixX3d out = wt.frame(tgt_e, ref_e, ref_ew);
  // Expected: the reference's displacement where each target vertex sits on it.
  const Eigen::MatrixX3d at_coarse = wt.on_reference(ref_e), at_wrinkled = wt.on_reference(ref_ew);
  const Eigen::MatrixX3d n_t = vertex_normals(s.tF, tgt_e);
  double err = 0, sig = 0;
  for (Eigen::Index i = 0; i < out.rows(); ++i) {
    const double expected = (at_wrinkled.row(i) - at_coarse.row(i)).norm() * ((at_wrinkled.row(i) - at_coarse.row(i)).dot(n_t.row(i)) < 0 ? -1 : 1);
    const double got = (out.row(i) - tgt_e.row(i)).dot(n_t.row(i));
    err += (got - expected) * (got - expected), sig += expected * expected;
  }
  const double relative = std::sqrt(err / sig);
  std::printf("wrinkle transfer: relative RMS error %.3f (signal RMS %.4f cm), registration surface RMS %.4f cm\n", relative,
              std::sqrt(sig / double(out.rows())), wt.registration().surface_rms);
  EXPECT_LT(relative, 0.35);  // measured 0.28
  EXPECT_LT(wt.registration().accepted_rms, 0.02);
  EXPECT_LT(wt.registration().surface_rms, 0.04);  // all vertices (measured 0.020)
  // Seen from the reference's vertices (the target's wrinkle interpolated
  // over its triangles), a target denser than the ripples keeps their depth.
  Eigen::VectorXd along(out.rows());
  for (Eigen::Index i = 0; i < out.rows(); ++i) along[i] = (out.row(i) - tgt_e.row(i)).dot(n_t.row(i));
  const WrinkleComparison c = wt.compare_on_reference(along, ref_e, ref_ew);
  std::printf("on the reference: %g vertices, kept %.3f, error RMS %.5f of %.5f cm\n", c.samples, c.kept(), c.error_rms(),
              c.reference_rms());
  EXPECT_GT(c.samples, 0.5 * double(ref_n.rows()));
  EXPECT_NEAR(c.kept(), 1.0, 0.2);
  EXPECT_LT(c.error_rms(), 0.35 * c.reference_rms());
  EXPECT_THROW(wt.compare_on_reference(along.head(10), ref_e, ref_ew), std::invalid_argument);
  // Without wrinkles the target keeps its own expression shape.
  const Eigen::MatrixX3d plain = wt.frame(tgt_e, ref_e, ref_e);
  EXPECT_LT(std::sqrt((plain - tgt_e).rowwise().squaredNorm().mean()), 1e-6);
}

TEST(WrinkleTransfer, TheTemporalTermLowersJitterAcrossFrames) {
  const Scene s;
  const Eigen::MatrixX3d ref_n = identity_face(s.ref, s.w_ref), tgt_n = identity_face(s.tgt, s.w_tgt);
  const WrinkleTransfer wt(s.tF, tgt_n, s.rF, ref_n, s.markers);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0, 0.01);  // per-frame jitter of a predicted map, cm
  struct Frame {
    Eigen::MatrixX3d tgt_e, ref_e, ref_ew;
  };
  std::vector<Frame> frames;
  for (int t = 0; t < 8; ++t) {
    const double w = 0.4 + 0.05 * t;
    const Eigen::VectorXd w_exp = expression_weights(s.ref, {fmt_weight("browInnerUp_L", w), fmt_weight("browInnerUp_R", w)});
    Frame f{expression_face(s.tgt, s.w_tgt, w_exp), expression_face(s.ref, s.w_ref, w_exp), {}};
    Eigen::VectorXd d = s.ripples(ref_n, w);
    for (Eigen::Index i = 0; i < d.size(); ++i) d[i] += std::abs(d[i]) > 1e-4 ? noise(rng) : 0.0;
    f.ref_ew = f.ref_e + (vertex_normals(s.rF, f.ref_e).array().colwise() * d.array()).matrix();
    frames.push_back(f);
  }
  auto jitter = [&](double lambda) {
    TriangleTransforms previous;
    Eigen::MatrixX3d last;
    double sum = 0;
    for (size_t t = 0; t < frames.size(); ++t) {
      const Eigen::MatrixX3d w = wt.frame(frames[t].tgt_e, frames[t].ref_e, frames[t].ref_ew, previous, lambda, &previous) - frames[t].tgt_e;
      if (t) sum += std::sqrt((w - last).rowwise().squaredNorm().mean());
      last = w;
    }
    return sum / double(frames.size() - 1);
  };
  const double eq14 = jitter(0), eq15 = jitter(0.2);
  std::printf("temporal jitter: Eq. 14 %.5f cm, Eq. 15 %.5f cm\n", eq14, eq15);
  EXPECT_LT(eq15, 0.9 * eq14);  // measured 0.0102 vs 0.0130 cm
}

// WrinkleSequence (what transfer.wrinkles runs): frame by frame the same
// result as WrinkleTransfer::frame with the last frame's transforms, the
// displacement along the target frame's normals, and the jitter of that
// displacement, lower with Eq. 15.
TEST(WrinkleTransfer, ASequenceCarriesEachFramesTransformsIntoTheNextAndMeasuresItsJitter) {
  const Scene s;
  const Eigen::MatrixX3d ref_n = identity_face(s.ref, s.w_ref), tgt_n = identity_face(s.tgt, s.w_tgt);
  const WrinkleTransfer wt(s.tF, tgt_n, s.rF, ref_n, s.markers);
  std::mt19937 rng(6);
  std::normal_distribution<double> noise(0, 0.01);
  std::vector<std::array<Eigen::MatrixX3d, 3>> frames;  // T'_e, Ŝ_e, Ŝ_{e+w}
  for (int t = 0; t < 5; ++t) {
    const double w = 0.5 + 0.1 * t;
    const Eigen::VectorXd w_exp = expression_weights(s.ref, {fmt_weight("browInnerUp_L", w), fmt_weight("browInnerUp_R", w)});
    const Eigen::MatrixX3d ref_e = expression_face(s.ref, s.w_ref, w_exp);
    Eigen::VectorXd d = s.ripples(ref_n, w);
    for (Eigen::Index i = 0; i < d.size(); ++i) d[i] += std::abs(d[i]) > 1e-4 ? noise(rng) : 0.0;
    frames.push_back({expression_face(s.tgt, s.w_tgt, w_exp), ref_e,
                      ref_e + (vertex_normals(s.rF, ref_e).array().colwise() * d.array()).matrix()});
  }
  auto run = [&](double lambda) {
    WrinkleSequence seq(wt, s.tF, tgt_n.rows(), lambda);
    TriangleTransforms previous;
    Eigen::VectorXd last;
    double jitter = 0;
    for (size_t t = 0; t < frames.size(); ++t) {
      const auto& [te, re, rew] = frames[t];
      const WrinkledFrame got = seq.next(te, re, rew);
      const Eigen::MatrixX3d want = wt.frame(te, re, rew, previous, lambda, &previous);
      EXPECT_LT((got.positions - want).cwiseAbs().maxCoeff(), 1e-12);
      const Eigen::VectorXd along = ((want - te).array() * vertex_normals(s.tF, te).array()).rowwise().sum();
      EXPECT_LT((got.displacement - along).cwiseAbs().maxCoeff(), 1e-12);
      if (t) jitter += std::sqrt((along - last).squaredNorm() / double(along.size()));
      last = along;
    }
    EXPECT_EQ(seq.frames(), frames.size());
    EXPECT_NEAR(seq.temporal_jitter(), jitter / double(frames.size() - 1), 1e-15);
    EXPECT_GT(seq.comparison().samples, 0);
    EXPECT_THROW(seq.next(frames[0][0].topRows(10), frames[0][1], frames[0][2]), std::invalid_argument);
    return seq.temporal_jitter();
  };
  EXPECT_LT(run(0.2), run(0));
}

// A per-vertex gain on the target (region gains in the target's regions):
// the result moves from T'_e by exactly gain times the ungained wrinkle, the
// comparison with the reference is of the ungained transfer, and a gain of
// the wrong size is an error.
TEST(WrinkleTransfer, AGainOnTheTargetScalesExactlyWhatReachesIt) {
  const Scene s;
  const Eigen::MatrixX3d ref_n = identity_face(s.ref, s.w_ref), tgt_n = identity_face(s.tgt, s.w_tgt);
  const WrinkleTransfer wt(s.tF, tgt_n, s.rF, ref_n, s.markers);
  const Eigen::VectorXd w_exp = expression_weights(s.ref, {fmt_weight("browInnerUp_L", 0.8), fmt_weight("browInnerUp_R", 0.8)});
  const Eigen::MatrixX3d ref_e = expression_face(s.ref, s.w_ref, w_exp), te = expression_face(s.tgt, s.w_tgt, w_exp);
  const Eigen::VectorXd d = s.ripples(ref_n, 0.8);
  const Eigen::MatrixX3d ref_ew = ref_e + (vertex_normals(s.rF, ref_e).array().colwise() * d.array()).matrix();
  WrinkleSequence plain(wt, s.tF, tgt_n.rows(), 0);
  const WrinkledFrame a = plain.next(te, ref_e, ref_ew);
  // Gain 0 on the left half (x > 0), 2 on the right.
  Eigen::VectorXd g(tgt_n.rows());
  for (Eigen::Index v = 0; v < g.size(); ++v) g[v] = tgt_n(v, 0) > 0 ? 0.0 : 2.0;
  WrinkleSequence gained(wt, s.tF, tgt_n.rows(), 0);
  gained.set_gain(g);
  const WrinkledFrame b = gained.next(te, ref_e, ref_ew);
  ASSERT_GT(a.displacement.cwiseAbs().maxCoeff(), 1e-3);
  for (Eigen::Index v = 0; v < g.size(); ++v) {
    EXPECT_NEAR(b.displacement[v], g[v] * a.displacement[v], 1e-12) << v;
    EXPECT_LT((b.positions.row(v) - (te.row(v) + g[v] * (a.positions.row(v) - te.row(v)))).norm(), 1e-12) << v;
  }
  EXPECT_NEAR(gained.comparison().kept(), plain.comparison().kept(), 1e-12);
  EXPECT_THROW(gained.set_gain(Eigen::VectorXd::Ones(5)), std::invalid_argument);
}

// The reference's map is extrapolated along its border (the outline, the
// eye and mouth openings), so whatever the reference carries on its border
// vertices must not reach the target: here 1 mm of noise on the border
// vertices alone, and nothing else. Before the border band was left out,
// the target triangles anchored on triangles touching it took the noise
// (ICT's squint showed it as a broad wash).
TEST(WrinkleTransfer, WhatTheReferenceCarriesOnItsBorderDoesNotReachTheTarget) {
  const Scene s;
  const Eigen::MatrixX3d ref_n = identity_face(s.ref, s.w_ref), tgt_n = identity_face(s.tgt, s.w_tgt);
  std::vector<int> uses(size_t(ref_n.rows()), 0);
  std::map<std::pair<int, int>, int> edges;
  for (Eigen::Index t = 0; t < s.rF.rows(); ++t)
    for (int k = 0; k < 3; ++k) {
      int a = s.rF(t, k), b = s.rF(t, (k + 1) % 3);
      if (a > b) std::swap(a, b);
      ++edges[{a, b}];
    }
  Eigen::MatrixX3d noisy = ref_n;
  const Eigen::MatrixX3d normals = vertex_normals(s.rF, ref_n);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 0.1);
  int border = 0;
  std::vector<uint8_t> on_border(size_t(ref_n.rows()), 0);
  for (const auto& [e, n] : edges)
    if (n == 1) on_border[size_t(e.first)] = on_border[size_t(e.second)] = 1;
  for (Eigen::Index v = 0; v < ref_n.rows(); ++v)
    if (on_border[size_t(v)]) noisy.row(v) += noise(rng) * normals.row(v), ++border;
  ASSERT_GT(border, 100);
  const WrinkleTransfer wt(s.tF, tgt_n, s.rF, ref_n, s.markers);
  const Eigen::MatrixX3d out = wt.frame(tgt_n, ref_n, noisy, {}, 0);
  const double moved = std::sqrt((out - tgt_n).rowwise().squaredNorm().mean());
  std::printf("border noise 0.1 cm on %d reference vertices: target moved %.2e cm RMS\n", border, moved);
  EXPECT_LT(moved, 1e-6);
}

// The low-pass on a flat square: cos(2πkx) (zero slope at both edges, as
// the filter's natural boundary wants) is an eigenfunction of the Laplacian
// with eigenvalue (2πk)², so it keeps 1 / (1 + ℓ²(2πk)²) of itself, on a
// coarse grid and a fine one alike; a constant is kept exactly.
TEST(SurfaceLowPass, ACosineKeepsItsAnalyticShareAtAnyDensity) {
  for (int n : {61, 121}) {  // 15 and 30 vertices per wavelength of the finer cosine
    const auto g = furrow::testing::grid_mesh(n);
    const SurfaceLowPass low(g.F, g.V, 0.1);
    for (int k : {1, 4}) {
      Eigen::VectorXd d(g.V.rows());
      for (Eigen::Index v = 0; v < d.size(); ++v) d[v] = std::cos(2 * M_PI * k * g.V(v, 0));
      const double expected = 1 / (1 + std::pow(0.1 * 2 * M_PI * k, 2));
      const double got = low.apply(d).dot(d) / d.squaredNorm();
      EXPECT_NEAR(got, expected, 0.03 * expected) << "n " << n << ", k " << k;
    }
    EXPECT_LT((low.apply(Eigen::VectorXd::Constant(g.V.rows(), 2.5)).array() - 2.5).abs().maxCoeff(), 1e-9);
  }
  const auto g = furrow::testing::grid_mesh(5);
  EXPECT_THROW(SurfaceLowPass(g.F, g.V, 0), std::invalid_argument);
  EXPECT_THROW(SurfaceLowPass(g.F, g.V, 0.1).apply(Eigen::VectorXd::Zero(3)), std::invalid_argument);
}

// The strain of analytic deformations of a square: a rigid motion of a bumpy
// sheet gives none; stretching by 5% along x and compressing by 2% along y
// gives 0.05 at every vertex (the larger of the two); rolling the flat
// sheet into a cylinder (bending without stretching) gives only the
// chords' shortening, (h/R)²/24 for edges h long; compressing the left
// half alone leaves the right half's vertices at 0.
TEST(SurfaceStrain, RigidMotionBendingStretchAndALocalCompression) {
  const auto bumpy = furrow::testing::grid_mesh(21, [](double x, double y) { return 0.2 * std::sin(3 * x) * std::cos(2 * y); });
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::MatrixX3d moved = (bumpy.V * R.transpose()).rowwise() + Eigen::RowVector3d(4, -1, 2);
  EXPECT_LT(vertex_strain(bumpy.F, bumpy.V, moved).cwiseAbs().maxCoeff(), 1e-12);

  const auto flat = furrow::testing::grid_mesh(21);
  Eigen::MatrixX3d stretched = flat.V;
  stretched.col(0) *= 1.05;
  stretched.col(1) *= 0.98;
  const Eigen::VectorXd s = vertex_strain(flat.F, flat.V, stretched);
  EXPECT_NEAR(s.minCoeff(), 0.05, 1e-12);
  EXPECT_NEAR(s.maxCoeff(), 0.05, 1e-12);

  Eigen::MatrixX3d rolled = flat.V;
  const double radius = 1;
  for (Eigen::Index v = 0; v < rolled.rows(); ++v) {
    const double a = flat.V(v, 0) / radius;
    rolled(v, 0) = radius * std::sin(a), rolled(v, 2) = radius * (1 - std::cos(a));
  }
  const double chord = std::pow(0.05 / radius, 2) / 24;  // the edges along x are 1/20 long
  EXPECT_LT(vertex_strain(flat.F, flat.V, rolled).maxCoeff(), 1.5 * chord);

  Eigen::MatrixX3d half = flat.V;
  for (Eigen::Index v = 0; v < half.rows(); ++v)
    if (flat.V(v, 0) < 0.5) half(v, 0) = 0.5 - 0.9 * (0.5 - flat.V(v, 0));
  const Eigen::VectorXd h = vertex_strain(flat.F, flat.V, half);
  for (Eigen::Index v = 0; v < h.size(); ++v) {
    if (flat.V(v, 0) < 0.45) EXPECT_NEAR(h[v], 0.1, 1e-12) << v;
    if (flat.V(v, 0) > 0.55) EXPECT_NEAR(h[v], 0, 1e-12) << v;
  }
  EXPECT_THROW(vertex_strain(flat.F, flat.V, flat.V.topRows(5)), std::invalid_argument);
}

// Sumner's least squares cannot give a target of another shape the
// reference's wrinkle transforms exactly; its residual spreads as a broad
// offset. Keeping the reference's own low frequencies (what it has at each
// target vertex's point, reference_wrinkle) removes that offset and leaves
// the ripples: the error's broad part falls, the whole error does not rise.
TEST(WrinkleTransfer, TheReferencesLowFrequenciesReplaceTheSolvesBroadOffset) {
  const Scene s;
  const Eigen::MatrixX3d ref_n = identity_face(s.ref, s.w_ref), tgt_n = identity_face(s.tgt, s.w_tgt);
  WrinkleTransfer wt(s.tF, tgt_n, s.rF, ref_n, s.markers);
  const Eigen::VectorXd w_exp = expression_weights(s.ref, {"mouthSmile_L=1", "mouthSmile_R=1", "eyeSquint_L=1", "eyeSquint_R=1"});
  const Eigen::MatrixX3d ref_e = expression_face(s.ref, s.w_ref, w_exp), tgt_e = expression_face(s.tgt, s.w_tgt, w_exp);
  const Eigen::VectorXd d = s.ripples(ref_n, 1);
  const Eigen::MatrixX3d ref_ew = ref_e + (vertex_normals(s.rF, ref_e).array().colwise() * d.array()).matrix();
  const Eigen::VectorXd expected = wt.reference_wrinkle(ref_e, ref_ew);
  // reference_wrinkle is the displacement along the normal, where each target vertex sits.
  const Eigen::MatrixX3d at_coarse = wt.on_reference(ref_e), at_wrinkled = wt.on_reference(ref_ew);
  for (Eigen::Index i = 0; i < expected.size(); i += 97)
    if (expected[i] != 0) EXPECT_NEAR(std::abs(expected[i]), (at_wrinkled.row(i) - at_coarse.row(i)).norm(), 2e-3) << i;
  const Eigen::MatrixX3d n_t = vertex_normals(s.tF, tgt_e);
  const SurfaceLowPass broad(s.tF, tgt_n, kReferenceLowFrequencyLength);
  auto errors = [&] {
    const Eigen::MatrixX3d out = wt.frame(tgt_e, ref_e, ref_ew, {}, 0);
    Eigen::VectorXd error = ((out - tgt_e).array() * n_t.array()).rowwise().sum().matrix() - expected;
    for (Eigen::Index i = 0; i < error.size(); ++i)
      if (expected[i] == 0) error[i] = 0;  // along the border the reference says nothing: no value to be near
    return std::pair<double, double>{std::sqrt(broad.apply(error).squaredNorm() / double(error.size())),
                                     std::sqrt(error.squaredNorm() / double(error.size()))};
  };
  const auto [plain_broad, plain_all] = errors();
  wt.keep_reference_low_frequencies(kReferenceLowFrequencyLength);
  EXPECT_DOUBLE_EQ(wt.reference_low_frequency_length(), kReferenceLowFrequencyLength);
  const auto [kept_broad, kept_all] = errors();
  std::printf("error's broad part: %.2e -> %.2e cm RMS; all of it %.2e -> %.2e\n", plain_broad, kept_broad, plain_all, kept_all);
  EXPECT_LT(kept_broad, 0.5 * plain_broad);
  EXPECT_LT(kept_all, plain_all);
  // Without wrinkles the target still keeps its own shape.
  EXPECT_LT(std::sqrt((wt.frame(tgt_e, ref_e, ref_e) - tgt_e).rowwise().squaredNorm().mean()), 1e-6);
  EXPECT_THROW(wt.keep_reference_low_frequencies(-1), std::invalid_argument);
}

// The real-time transfer (realtime_wrinkles.h) on a flat reference whose
// UVs are its (x, y) and a finer target on the same square: a map that is a
// ramp in u becomes that ramp at the target's vertices (sampling and
// barycentric weights reproduce linear fields), along the target's normals;
// with a previous frame's wrinkle, Eq. 15's closed form blends the two.
TEST(RealtimeWrinkles, ALinearMapArrivesExactlyAndEq15BlendsWithThePreviousFrame) {
  const auto ref = furrow::testing::grid_mesh(9), tgt = furrow::testing::grid_mesh(23);
  Eigen::MatrixXd uv(ref.F.rows(), 6);
  for (Eigen::Index f = 0; f < ref.F.rows(); ++f)
    for (int c = 0; c < 3; ++c) uv(f, 2 * c) = ref.V(ref.F(f, c), 0), uv(f, 2 * c + 1) = ref.V(ref.F(f, c), 1);
  const TriMesh reference = mesh_from_arrays(ref.F, ref.V, uv);
  const int size = 64;
  const RealtimeWrinkleTransfer rt(reference, ref.V, size, tgt.F, tgt.V, 2.0);  // the target twice the reference's units
  std::vector<float> map(size_t(size) * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) map[size_t(y) * size + size_t(x)] = float(0.01 * (x + 0.5) / size);  // 0.01 · u
  Eigen::VectorXd wrinkle;
  const Eigen::MatrixX3d out = rt.frame(tgt.V, map, 0.2, wrinkle);
  const Eigen::MatrixX3d n = vertex_normals(tgt.F, tgt.V);
  int checked = 0;
  for (Eigen::Index v = 0; v < tgt.V.rows(); ++v) {
    // Away from the border column of reference vertices, which sample the
    // map's clamped edge texels: there the field is no longer linear.
    const double u = tgt.V(v, 0), expected = 2.0 * 0.01 * u;
    if (u < 0.125 - 1e-12 || u > 0.875 + 1e-12) continue;
    ++checked;
    ASSERT_NEAR(wrinkle[v], expected, 1e-9) << "vertex " << v;
    ASSERT_LT((out.row(v) - tgt.V.row(v) - expected * n.row(v)).norm(), 1e-9);
  }
  EXPECT_GT(checked, 300);
  // The next frame, a map of zeros: Eq. 15 keeps λ/(1+λ) of the last wrinkle.
  const Eigen::VectorXd last = wrinkle;
  (void)rt.frame(tgt.V, std::vector<float>(map.size(), 0.0f), 0.2, wrinkle);
  EXPECT_LT((wrinkle - last * (0.2 / 1.2)).norm(), 1e-12);
  EXPECT_THROW(rt.wrinkle_of(std::vector<float>(10, 0.0f)), std::invalid_argument);
}
