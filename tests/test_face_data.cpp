// Face data stages against independent expectations: the procedural face,
// strain wrinkles on analytic deformations, the N-mode SVD, fitting with
// known answers, tensorization round trips, capture resampling, synthetic
// capture -> ingest, and readers on real data from ../shared/data.
#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <random>

#include "base/geometry/boundary_loops.h"
#include "base/geometry/mesh_arrays.h"
#include "nodes/stages/bilinear/bilinear_model.h"
#include "nodes/stages/bilinear/face_tensor.h"
#include "nodes/stages/bilinear/fit.h"
#include "nodes/stages/capture/capture.h"
#include "nodes/stages/capture/synthetic_capture.h"
#include "nodes/stages/face_model/expression_animation.h"
#include "nodes/stages/face_model/facewarehouse.h"
#include "nodes/stages/face_model/ict_facekit.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "nodes/stages/mesh_io/obj_writer.h"
#include "nodes/stages/tensorize/uv_map.h"
#include "nodes/stages/wrinkles/skin_layout.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"
#include "test_meshes.h"
#include "test_support.h"

using namespace furrow;
using furrow::test::shared_data;
using furrow::test::TempDir;
namespace fs = std::filesystem;

namespace {

const FaceModel& small_face() {
  static const FaceModel m = make_procedural_face({48});
  return m;
}

// A flat w×h grid (spacing 0.1) in the z = 0 plane with UVs.
TriMesh flat_grid(int w, int h) {
  TriMesh m;
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) m.add_vertex(TriMesh::Point(0.1 * x, 0.1 * y, 0));
  m.request_halfedge_texcoords2D();
  for (int y = 0; y + 1 < h; ++y)
    for (int x = 0; x + 1 < w; ++x) {
      auto v = [&](int a, int b) { return TriMesh::VertexHandle(b * w + a); };
      for (auto f : {m.add_face(v(x, y), v(x + 1, y), v(x + 1, y + 1)), m.add_face(v(x, y), v(x + 1, y + 1), v(x, y + 1))})
        for (auto he : m.fh_range(f)) {
          auto p = m.point(m.to_vertex_handle(he));
          m.set_texcoord2D(he, TriMesh::TexCoord2D(p[0] / (0.1 * (w - 1)), p[1] / (0.1 * (h - 1))));
        }
    }
  return m;
}

double rms(const Eigen::VectorXd& v) { return v.size() ? std::sqrt(v.squaredNorm() / double(v.size())) : 0.0; }

}  // namespace

TEST(ProceduralFace, DefaultHasTheAdvertisedContentAndIsDeterministic) {
  const FaceModel a = make_procedural_face(), b = make_procedural_face();
  EXPECT_GT(a.n_vertices(), 5500u);
  EXPECT_LT(a.n_vertices(), 7000u);
  EXPECT_GE(a.n_identity_modes(), 30);
  EXPECT_GE(a.n_expressions(), 20);
  EXPECT_EQ(a.landmarks.size(), 68u);
  EXPECT_TRUE(a.neutral.has_halfedge_texcoords2D());
  EXPECT_EQ(positions_of(a.neutral), positions_of(b.neutral));
  EXPECT_EQ(a.identity_modes, b.identity_modes);
  EXPECT_EQ(a.expression_deltas, b.expression_deltas);
  for (auto f : a.neutral.faces())
    for (auto h : a.neutral.fh_range(f)) {
      auto t = a.neutral.texcoord2D(h);
      ASSERT_GE(t[0], 0.0);
      ASSERT_LE(t[0], 1.0);
      ASSERT_GE(t[1], 0.0);
      ASSERT_LE(t[1], 1.0);
    }
  for (const char* e : {"browInnerUp_L", "browDown_R", "eyeSquint_L", "mouthSmile_R", "noseSneer_L", "jawOpen", "mouthPucker"})
    EXPECT_GE(a.expression_index(e), 0) << e;
}

// The face's edges are curves, not the grid's staircase: along the outline
// the boundary turns at most 20 degrees from one vertex to the next (a
// staircase turns 90), at 108 rows and at 44; at 108 rows each eye opening
// and the mouth is one loop that turns sharply (over 60 degrees) only at
// its two corners, each one vertex or two where the tip falls between
// grid points (at 44 an eye has 12 vertices: a polygon, not a curve).
TEST(ProceduralFace, TheOutlineTheEyesAndTheMouthAreSmoothCurves) {
  for (int rows : {108, 44}) {
    const FaceModel m = make_procedural_face({rows});
    const TriMesh& mesh = m.neutral;
    std::vector<std::vector<TriMesh::VertexHandle>> loops = boundary_loops(mesh);
    ASSERT_EQ(loops.size(), 4u) << rows << " rows: the outline, two eyes, the mouth";
    std::sort(loops.begin(), loops.end(), [](auto& a, auto& b) { return a.size() > b.size(); });
    for (size_t l = 0; l < loops.size(); ++l) {
      const auto& loop = loops[l];
      int sharp = 0;
      double largest = 0;
      for (size_t i = 0; i < loop.size(); ++i) {
        const auto a = mesh.point(loop[(i + loop.size() - 1) % loop.size()]), b = mesh.point(loop[i]),
                   c = mesh.point(loop[(i + 1) % loop.size()]);
        const Eigen::Vector2d u(b[0] - a[0], b[1] - a[1]), w(c[0] - b[0], c[1] - b[1]);
        const double turn = std::abs(std::atan2(u.x() * w.y() - u.y() * w.x(), u.dot(w))) * 180 / M_PI;
        largest = std::max(largest, turn);
        sharp += turn > 60;
      }
      if (l == 0) {
        EXPECT_LT(largest, 20.0) << rows << " rows: the outline";
      } else if (rows == 108) {
        EXPECT_LE(sharp, 4) << rows << " rows: opening " << l << " (" << loop.size() << " vertices)";
      }
    }
  }
}

TEST(ProceduralFace, LandmarksAreAnatomicallyOrdered) {
  const FaceModel& m = small_face();
  auto p = [&](int l) { return m.neutral.point(TriMesh::VertexHandle(m.landmarks[size_t(l)])); };
  EXPECT_LT(p(8)[1], p(57)[1]);   // chin below the lower lip
  EXPECT_LT(p(57)[1], p(33)[1]);  // mouth below the nose
  EXPECT_LT(p(33)[1], p(27)[1]);  // nose tip below the nose root
  EXPECT_LT(p(36)[0], p(45)[0]);  // right eye corner at -x, left at +x
  EXPECT_GT(p(30)[2], p(36)[2]);  // the nose tip stands out of the eye sockets
  EXPECT_GT(p(19)[1], p(37)[1]);  // brows above the eyes
}

TEST(ProceduralFace, BrowRaiseMovesTheBrowUpAndKeepsTheHairline) {
  const FaceModel& m = small_face();
  const Eigen::VectorXd w = expression_weights(m, {"browInnerUp_L=1"});
  const Eigen::MatrixX3d p0 = positions_of(m.neutral), p1 = expression_face(m, Eigen::VectorXd(), w);
  const int brow = m.landmarks[22];  // left inner brow
  EXPECT_GT(p1(brow, 1) - p0(brow, 1), 0.2);
  double top_motion = 0;  // the topmost vertices (hairline) barely move
  for (auto v : m.neutral.vertices())
    if (m.neutral.point(v)[1] > 9.0) top_motion = std::max(top_motion, (p1 - p0).row(v.idx()).norm());
  EXPECT_LT(top_motion, 0.05);
  EXPECT_THROW(expression_weights(m, {"browRaise"}), std::invalid_argument);
}

// Keyframes are held exactly, in-betweens ease monotonically from one key
// to the next (smoothstep: symmetric about the midpoint), and the count is
// keys·hold + (keys − 1)·transition.
TEST(ExpressionAnimation, KeysAreHeldAndInBetweensEaseMonotonically) {
  const Eigen::VectorXd a = Eigen::Vector2d(0, 1), b = Eigen::Vector2d(1, 0), c = Eigen::Vector2d(0.5, 0.5);
  const auto f = keyframe_expressions({a, b, c}, 5, 2);
  ASSERT_EQ(f.size(), 3u * 2 + 2u * 5);
  EXPECT_EQ(f[0], a);
  EXPECT_EQ(f[1], a);
  EXPECT_EQ(f[7], b);
  EXPECT_EQ(f[8], b);
  EXPECT_EQ(f.back(), c);
  for (int i = 2; i < 7; ++i) {
    EXPECT_GT(f[i][0], f[i - 1][0]) << i;
    EXPECT_NEAR(f[i][0] + f[i][1], 1.0, 1e-12) << i;  // on the segment from a to b
  }
  EXPECT_NEAR(f[4][0], 0.5, 1e-12);                      // the middle in-between of five
  EXPECT_NEAR(f[2][0] + f[6][0], 1.0, 1e-12);            // symmetric ease
  EXPECT_LT(f[2][0], 1.0 / 6.0);                         // slower than linear at the key
  EXPECT_EQ(keyframe_expressions({a}, 3, 0).size(), 1u);  // a lone key is one frame
  EXPECT_THROW(keyframe_expressions({}, 3, 1), std::invalid_argument);
  EXPECT_THROW(keyframe_expressions({a, Eigen::VectorXd::Zero(3)}, 3, 1), std::invalid_argument);
  EXPECT_THROW(keyframe_expressions({a, b}, 0, 0), std::invalid_argument);
}

TEST(Wrinkles, UniaxialCompressionMakesCrestsAcrossItAndStretchMakesNone) {
  const TriMesh grid = flat_grid(81, 41);
  const Eigen::MatrixX3d p0 = positions_of(grid);
  Eigen::MatrixX3d squeezed = p0, stretched = p0;
  squeezed.col(0) *= 0.8, stretched.col(0) *= 1.2;
  WrinkleParams prm;
  prm.fine_detail = 0;
  prm.wavelength = 1.0;
  WrinkleFields f;
  const Eigen::VectorXd d = strain_wrinkles(grid, p0, squeezed, prm, {}, &f);
  // Compression 0.2 everywhere, along x.
  EXPECT_NEAR(f.compression.mean(), 0.2, 0.01);
  EXPECT_GT(std::abs(f.direction(1000, 0)), 0.99);
  // Crests run along y: the displacement varies along x, hardly along y.
  double along_x = 0, along_y = 0;
  for (int y = 5; y < 36; ++y)
    for (int x = 5; x < 75; ++x) {
      along_x += std::abs(d[y * 81 + x + 1] - d[y * 81 + x]);
      along_y += std::abs(d[(y + 1) * 81 + x] - d[y * 81 + x]);
    }
  EXPECT_GT(along_x, 4 * along_y);
  EXPECT_GT(d.cwiseAbs().maxCoeff(), 0.3 * prm.depth);
  // Stretching compresses nothing: no wrinkles at all.
  const Eigen::VectorXd none = strain_wrinkles(grid, p0, stretched, prm);
  EXPECT_EQ(none.cwiseAbs().maxCoeff(), 0.0);
}

TEST(Wrinkles, AmplitudeGrowsWithCompressionAndDependsOnTheSubject) {
  const TriMesh grid = flat_grid(61, 31);
  const Eigen::MatrixX3d p0 = positions_of(grid);
  WrinkleParams prm;
  prm.fine_detail = 0;
  double last = 0;
  for (double s : {0.95, 0.9, 0.8}) {
    Eigen::MatrixX3d p1 = p0;
    p1.col(0) *= s;
    const double a = rms(strain_wrinkles(grid, p0, p1, prm));
    EXPECT_GT(a, last) << "scale " << s;
    last = a;
  }
  const Eigen::VectorXd w1 = Eigen::VectorXd::Constant(10, 1.0), w2 = Eigen::VectorXd::Constant(10, -1.0);
  const SubjectTraits t1 = subject_traits(w1, 0.3), t2 = subject_traits(w2, 0.3);
  EXPECT_NE(t1.wavelength, t2.wavelength);
  EXPECT_LE(std::abs(t1.wavelength - 1), 0.3);
}

TEST(Wrinkles, FamiliarExpressionWrinklesAppearWhereSkinCompresses) {
  const FaceModel m = make_procedural_face({80});
  const Eigen::MatrixX3d p0 = positions_of(m.neutral);
  auto region_rms = [&](const Eigen::VectorXd& d, double ylo, double yhi, double xmax) {
    double s = 0;
    int n = 0;
    for (auto v : m.neutral.vertices()) {
      auto q = m.neutral.point(v);
      if (q[1] >= ylo && q[1] <= yhi && std::abs(q[0]) <= xmax) s += d[v.idx()] * d[v.idx()], ++n;
    }
    return std::sqrt(s / std::max(n, 1));
  };
  WrinkleParams prm;
  prm.fine_detail = 0;
  const Eigen::VectorXd raise = strain_wrinkles(
      m.neutral, p0, expression_face(m, {}, expression_weights(m, {"browInnerUp_L", "browInnerUp_R", "browOuterUp_L", "browOuterUp_R"})), prm);
  EXPECT_GT(region_rms(raise, 5.0, 8.5, 4.0), 5 * region_rms(raise, -10, -6, 4.0));  // forehead, not chin
  const Eigen::VectorXd smile = strain_wrinkles(m.neutral, p0, expression_face(m, {}, expression_weights(m, {"mouthSmile_L", "mouthSmile_R"})), prm);
  EXPECT_GT(region_rms(smile, -6.0, -2.5, 4.0), 5 * region_rms(smile, 5.0, 8.5, 4.0));  // around the mouth, not the forehead
}

// Real skin folds in the same places each time; a learned model relies on it.
// Crests must not slide as an expression grows or another one joins in.
TEST(Wrinkles, CrestsStayInPlaceAcrossIntensityAndCombination) {
  const FaceModel m = make_procedural_face();
  const Eigen::VectorXd w_id = Eigen::VectorXd::Zero(m.n_identity_modes());
  const Eigen::MatrixX3d p0 = identity_face(m, w_id);
  WrinkleParams prm;
  prm.fine_detail = 0;
  auto wrinkles = [&](std::vector<std::string> specs) {
    return strain_wrinkles(m.neutral, p0, expression_face(m, w_id, expression_weights(m, specs)), prm);
  };
  // Correlation over where the reference has furrows (the other's extra furrows elsewhere do not count).
  auto crest_correlation = [](const Eigen::VectorXd& ref, const Eigen::VectorXd& other) {
    const Eigen::ArrayXd w = (ref.array().abs() > 0.005).cast<double>();
    return (ref.array() * other.array() * w).sum() /
           std::sqrt((ref.array().square() * w).sum() * (other.array().square() * w).sum());
  };
  const std::vector<std::string> raise = {"browInnerUp_L", "browInnerUp_R", "browOuterUp_L", "browOuterUp_R"};
  const Eigen::VectorXd full = wrinkles(raise);
  EXPECT_GT(crest_correlation(full, wrinkles({"browInnerUp_L=0.6", "browInnerUp_R=0.6", "browOuterUp_L=0.6", "browOuterUp_R=0.6"})), 0.95);
  std::vector<std::string> with_smile = raise;
  with_smile.insert(with_smile.end(), {"mouthSmile_L", "mouthSmile_R"});
  EXPECT_GT(crest_correlation(full, wrinkles(with_smile)), 0.95);
  const Eigen::VectorXd frown = wrinkles({"browDown_L", "browDown_R"});
  EXPECT_GT(crest_correlation(frown, wrinkles({"browDown_L=0.6", "browDown_R=0.6"})), 0.9);
  // Independent check that the measure can fail: frown and raise crest elsewhere.
  EXPECT_LT(std::abs(crest_correlation(full, frown)), 0.5);
}

// What a capture performs: every expression alone, both sides of each sided
// pair together, then the gestures, in that order.
TEST(Capture, PerformancesAreSinglesBilateralPairsAndGestures) {
  const FaceModel m = make_procedural_face();
  SyntheticCaptureOptions o;
  o.gestures = {"browInnerUp_L+browInnerUp_R+browOuterUp_L=0.5"};
  const Eigen::MatrixXd p = capture_performances(m, o);
  int sided = 0;
  for (auto& n : m.expression_names) sided += n.size() > 2 && n.compare(n.size() - 2, 2, "_L") == 0;
  ASSERT_EQ(p.rows(), m.n_expressions() + sided + 1);
  for (int e = 0; e < m.n_expressions(); ++e) EXPECT_EQ(p.row(e).sum(), 1.0) << e;
  const int down_l = m.expression_index("browDown_L"), down_r = m.expression_index("browDown_R");
  bool frown = false;
  for (Eigen::Index r = m.n_expressions(); r < p.rows() - 1; ++r) {
    EXPECT_EQ(p.row(r).sum(), 2.0);
    frown |= p(r, down_l) == 1 && p(r, down_r) == 1;
  }
  EXPECT_TRUE(frown);
  EXPECT_DOUBLE_EQ(p.row(p.rows() - 1).sum(), 2.5);
  EXPECT_EQ(p(p.rows() - 1, m.expression_index("browOuterUp_L")), 0.5);
  o.bilateral = false;
  EXPECT_EQ(capture_performances(m, o).rows(), m.n_expressions() + 1);
  o.gestures = {"browInnerUp_L+frownHard"};
  try {
    capture_performances(m, o);
    ADD_FAILURE() << "an unknown expression in a gesture must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("browInnerUp_L+frownHard"), std::string::npos) << e.what();
  }
}

// The session protocol: every subject performs everything of the pool, each
// alone at one keyframe (max_active 1) at 0.5-1 of max_weight.
TEST(Capture, SessionProtocolPerformsEveryExpressionPairAndGesture) {
  const FaceModel m = make_procedural_face();
  SyntheticCaptureOptions o;
  o.gestures = {"browInnerUp_L+browInnerUp_R+browOuterUp_L+browOuterUp_R"};
  const Eigen::MatrixXd pool = capture_performances(m, o);
  o.seconds = 0.8 * double(pool.rows() + 1), o.fps = 10, o.keyframe_interval = 0.8, o.max_active = 1;
  for (uint64_t subject : {1, 2}) {
    const Eigen::MatrixXd w = expression_trajectory(m, o, subject);
    for (Eigen::Index r = 0; r < pool.rows(); ++r) {
      // Keyframe k sits at frame 8k, where the weights are its target.
      bool performed = false;
      for (Eigen::Index f = 0; f < w.rows(); f += 8) {
        const double c = w.row(f).dot(pool.row(r)) / pool.row(r).squaredNorm();
        performed |= c >= 0.5 * o.max_weight - 1e-12 && (w.row(f) - c * pool.row(r)).norm() < 1e-12;
      }
      EXPECT_TRUE(performed) << "performance " << r << " of subject " << subject;
    }
  }
  o.protocol = "random";
  const Eigen::MatrixXd r = expression_trajectory(m, o, 1);
  int unseen = 0;
  for (int e = 0; e < m.n_expressions(); ++e) unseen += r.col(e).maxCoeff() < 0.5 * o.max_weight;
  EXPECT_GT(unseen, 0);  // what the session protocol is for
  o.protocol = "improvised";
  EXPECT_THROW(expression_trajectory(m, o, 1), std::invalid_argument);
}

// An opening: every session begins with its entries, in order, at
// max_weight, one per keyframe, whatever the subject; then the shuffled
// script goes on; an unknown expression in it is an error naming it.
TEST(Capture, EverySessionOpensWithTheStandardSet) {
  const FaceModel m = make_procedural_face();
  SyntheticCaptureOptions o;
  o.opening = {"browInnerUp_L+browInnerUp_R+browOuterUp_L+browOuterUp_R", "mouthSmile_L=0.5+mouthSmile_R=0.5"};
  o.seconds = 4, o.fps = 10, o.keyframe_interval = 0.4, o.max_weight = 0.9;
  for (uint64_t subject : {1, 2, 3}) {
    const Eigen::MatrixXd w = expression_trajectory(m, o, subject);
    // Keyframe k sits at frame 4k.
    for (size_t k = 0; k < o.opening.size(); ++k)
      EXPECT_LT((w.row(Eigen::Index(4 * (k + 1))).transpose() - 0.9 * expression_from_entry(m, o.opening[k])).norm(), 1e-12)
          << "subject " << subject << ", opening " << k;
    EXPECT_GT((w.row(12) - w.row(8)).norm(), 1e-3) << "the script goes on after the opening";
  }
  o.opening = {"browInnerUp_L+frownHard"};
  try {
    expression_trajectory(m, o, 1);
    ADD_FAILURE() << "an unknown expression in the opening must throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("opening 'browInnerUp_L+frownHard'"), std::string::npos) << e.what();
  }
}

TEST(Bilinear, ReconstructionErrorFallsWithComponentsAndVanishesAtFullRank) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> n01(0, 1);
  FaceTensor t;
  t.identities = 7, t.expressions = 5;
  // A genuinely bilinear tensor plus a little noise: faces = Σ core·a_i·b_j.
  const int rows = 60;
  Eigen::MatrixXd A(7, 4), B(5, 3), core(rows, 12);
  for (auto* m : {&A, &B, &core})
    for (Eigen::Index i = 0; i < m->size(); ++i) m->data()[i] = n01(rng);
  t.faces.resize(rows, 35);
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 5; ++j) {
      Eigen::VectorXd f = Eigen::VectorXd::Zero(rows);
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 3; ++b) f += core.col(a * 3 + b) * A(i, a) * B(j, b);
      for (int r = 0; r < rows; ++r) f[r] += 0.05 * n01(rng);
      t.faces.col(i * 5 + j) = f;
    }
  auto error = [&](int kid, int kexp) {
    const BilinearModel m = build_bilinear_model(t, kid, kexp);
    double e = 0;
    for (int i = 0; i < 7; ++i)
      for (int j = 0; j < 5; ++j)
        e += (m.evaluate(m.u_id.row(i).transpose(), m.u_exp.row(j).transpose()) - t.faces.col(i * 5 + j)).squaredNorm();
    return std::sqrt(e / double(t.faces.size()));
  };
  const double e1 = error(1, 1), e2 = error(2, 2), e4 = error(4, 3), full = error(7, 5);
  EXPECT_GT(e1, e2);
  EXPECT_GT(e2, e4);
  EXPECT_LT(e4, 0.06);  // the noise level
  EXPECT_LT(full, 1e-10);
  // The factor matrices are orthonormal.
  const BilinearModel m = build_bilinear_model(t, 7, 5);
  EXPECT_LT((m.u_id.transpose() * m.u_id - Eigen::MatrixXd::Identity(7, 7)).norm(), 1e-10);
}

// The data tensor of a linear face model: column i·E + j is identity i with
// expression j at weight 1 (j = 0 neutral); the bilinear model built on all
// of it reproduces its faces, and new subjects fit about as well as the
// truncation allows.
TEST(Bilinear, FaceTensorOfAFaceModelHoldsEachIdentitysExpressionsAndFitsNewSubjects) {
  const FaceModel fm = make_procedural_face({30});
  std::mt19937_64 rng(3);
  std::normal_distribution<double> normal(0, fm.identity_sigma);
  Eigen::MatrixXd ids(5, fm.n_identity_modes());
  for (Eigen::Index k = 0; k < ids.size(); ++k) ids.data()[k] = normal(rng);
  const std::vector<std::string> chosen = {"browInnerUp_L", "jawOpen"};
  int called = 0;
  const FaceTensor t = face_tensor_of(fm, ids, chosen, [&](int i) { EXPECT_EQ(i, called++); });
  EXPECT_EQ(called, 5);
  ASSERT_EQ(t.expressions, 3);
  EXPECT_EQ(t.expression_names, (std::vector<std::string>{"neutral", "browInnerUp_L", "jawOpen"}));
  Eigen::VectorXd jaw = Eigen::VectorXd::Zero(fm.n_expressions());
  jaw[fm.expression_index("jawOpen")] = 1;
  EXPECT_LT((t.faces.col(3 * 3 + 2) - stacked_of(expression_face(fm, ids.row(3).transpose(), jaw))).norm(), 1e-12);
  EXPECT_LT((t.faces.col(3 * 3 + 0) - stacked_of(expression_face(fm, ids.row(3).transpose(), Eigen::VectorXd::Zero(fm.n_expressions())))).norm(),
            1e-12);
  EXPECT_EQ(face_tensor_of(fm, ids, {}).expressions, fm.n_expressions() + 1);  // empty: every expression
  EXPECT_THROW(face_tensor_of(fm, ids, {"jawOpne"}), std::invalid_argument);

  const BilinearModel full = build_bilinear_model(t, 5, 3), cut = build_bilinear_model(t, 2, 3);
  const BilinearQuality qf = bilinear_quality(full, t), qc = bilinear_quality(cut, t);
  EXPECT_LT(qf.train_rms, 1e-9);
  EXPECT_NEAR(qf.id_energy_kept, 1.0, 1e-12);
  EXPECT_GT(qc.train_rms, 1e-4);
  EXPECT_LT(qc.id_energy_kept, 1.0);
  // Five training subjects span little of the identity space: a new subject
  // fits worse than the training faces reproduce, and the same seed gives
  // the same subjects.
  const double held = held_out_fit_rms(full, fm, t, 4, 9);
  // With more training subjects the model spans more of the identity space,
  // and new subjects fit closer.
  Eigen::MatrixXd many(30, fm.n_identity_modes());
  for (Eigen::Index k = 0; k < many.size(); ++k) many.data()[k] = normal(rng);
  const FaceTensor wide = face_tensor_of(fm, many, chosen);
  const double held_many = held_out_fit_rms(build_bilinear_model(wide, 30, 3), fm, wide, 4, 9);
  std::printf("held-out fit RMS: 5 training subjects %.3g cm, 30 subjects %.3g cm (training faces %.2g)\n", held, held_many,
              qf.train_rms);
  EXPECT_LT(held_many, 0.5 * held);  // measured 0.029 vs 0.33 cm
  EXPECT_GT(held, qf.train_rms);
  EXPECT_EQ(held, held_out_fit_rms(full, fm, t, 4, 9));
}

TEST(Fit, UmeyamaRecoversAKnownSimilarity) {
  std::mt19937_64 rng(2);
  std::normal_distribution<double> n01(0, 1);
  Eigen::Matrix3Xd src(3, 30);
  for (Eigen::Index i = 0; i < src.size(); ++i) src.data()[i] = n01(rng);
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Vector3d t(1, -2, 0.5);
  const Eigen::Matrix3Xd dst = ((1.7 * R * src).colwise() + t);
  const Similarity s = umeyama(src, dst);
  EXPECT_NEAR(s.scale, 1.7, 1e-10);
  EXPECT_LT((s.rotation - R).norm(), 1e-10);
  EXPECT_LT((s.translation - t).norm(), 1e-10);
}

TEST(Fit, RecoversKnownWeightsOfANoisyTransformedModelFace) {
  const FaceModel& fm = small_face();
  std::mt19937_64 rng(9);
  std::normal_distribution<double> n01(0, 1);
  FaceTensor t;
  t.identities = 12, t.expressions = 6;
  t.faces.resize(Eigen::Index(3 * fm.n_vertices()), 72);
  for (int i = 0; i < 12; ++i) {
    Eigen::VectorXd w(fm.n_identity_modes());
    for (auto& x : w) x = n01(rng);
    for (int j = 0; j < 6; ++j) {
      Eigen::VectorXd e = Eigen::VectorXd::Zero(fm.n_expressions());
      if (j) e[fm.expression_index(std::vector<std::string>{"jawOpen", "mouthSmile_L", "browInnerUp_R", "eyeBlink_L", "mouthPucker"}[size_t(j - 1)])] = 1;
      t.faces.col(i * 6 + j) = stacked_of(expression_face(fm, w, e));
    }
  }
  const BilinearModel bm = build_bilinear_model(t, 12, 6);
  // The truth: between two training subjects, half an expression.
  const Eigen::VectorXd w_id = 0.5 * (bm.u_id.row(3) + bm.u_id.row(8)).transpose();
  const Eigen::VectorXd w_exp = (0.5 * bm.u_exp.row(0) + 0.5 * bm.u_exp.row(2)).transpose();
  const Eigen::MatrixX3d truth = bm.face(w_id, w_exp);
  // Moved rigidly, with 0.2 mm of noise.
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitY()).toRotationMatrix();
  Eigen::MatrixX3d target(truth.rows(), 3);
  for (Eigen::Index v = 0; v < truth.rows(); ++v) {
    target.row(v) = (R * truth.row(v).transpose() + Eigen::Vector3d(2, 1, -3)).transpose();
    for (int c = 0; c < 3; ++c) target(v, c) += 0.02 * n01(rng);
  }
  FitOptions o;
  const FitResult r = fit_bilinear(bm, target, o);
  EXPECT_LT((r.target_to_model.rotation - R.transpose()).norm(), 1e-2);
  // The weights are known only up to the model's scale ambiguity
  // (s·w_id, w_exp/s), so compare their outer product and the face.
  const Eigen::MatrixXd outer_true = w_id * w_exp.transpose(), outer_fit = r.w_id * r.w_exp.transpose();
  const double cosine = (outer_fit.array() * outer_true.array()).sum() / (outer_fit.norm() * outer_true.norm());
  EXPECT_GT(cosine, 0.98);
  std::cout << "outer-product cosine " << cosine << ", relative error " << (outer_fit - outer_true).norm() / outer_true.norm() << "\n";
  EXPECT_LT(rms_distance(bm.face(r.w_id, r.w_exp), truth), 0.02);
  EXPECT_LT(r.marker_rms, 0.02 * std::sqrt(3.0) * 1.1);  // the noise level
  EXPECT_THROW(fit_bilinear(bm, Eigen::MatrixX3d::Zero(10, 3), o), std::invalid_argument);
}

// A bilinear model of 24 random subjects (drawn from `rng`) of the small
// face, each neutral and with five expressions at full weight.
const std::vector<std::string> kFitShapes{"jawOpen", "mouthSmile_L", "browInnerUp_R", "eyeBlink_L", "mouthPucker"};

Eigen::VectorXd fit_shape(int j, double amount) {  // j = 0: neutral, else kFitShapes[j - 1]
  const FaceModel& fm = small_face();
  Eigen::VectorXd e = Eigen::VectorXd::Zero(fm.n_expressions());
  if (j) e[fm.expression_index(kFitShapes[size_t(j - 1)])] = amount;
  return e;
}

BilinearModel small_bilinear(std::mt19937_64& rng, std::vector<Eigen::VectorXd>* identities = nullptr) {
  const FaceModel& fm = small_face();
  std::normal_distribution<double> n01(0, 1);
  FaceTensor t;
  t.identities = 24, t.expressions = 6;
  t.faces.resize(Eigen::Index(3 * fm.n_vertices()), 24 * 6);
  for (int i = 0; i < 24; ++i) {
    Eigen::VectorXd w(fm.n_identity_modes());
    for (auto& x : w) x = fm.identity_sigma * n01(rng);
    if (identities) identities->push_back(w);
    for (int j = 0; j < 6; ++j) t.faces.col(i * 6 + j) = stacked_of(expression_face(fm, w, fit_shape(j, 1.0)));
  }
  return build_bilinear_model(t, 24, 6);
}

TEST(Fit, ThePriorKeepsALandmarkFitOfANewFacePlausible) {
  // A subject the model has not seen, fitted on the 68 landmarks only: with
  // 24 + 6 components the plain least squares (Eq. 12-13) bends the face
  // between the landmarks; the prior (marker_noise) keeps it near the truth.
  const FaceModel& fm = small_face();
  std::mt19937_64 rng(21);
  std::normal_distribution<double> n01(0, 1);
  auto face = [&](const Eigen::VectorXd& w, int j) { return expression_face(fm, w, fit_shape(j, 1.0)); };
  const BilinearModel bm = small_bilinear(rng);
  double plain = 0, with_prior = 0;
  for (int k = 0; k < 3; ++k) {
    Eigen::VectorXd w(fm.n_identity_modes());
    for (auto& x : w) x = fm.identity_sigma * n01(rng);
    const Eigen::MatrixX3d target = face(w, 1 + k);
    FitOptions o;
    o.markers = fm.landmarks;
    o.rigid = false;
    const FitResult a = fit_bilinear(bm, target, o);
    o.marker_noise = 0.03;
    const FitResult b = fit_bilinear(bm, target, o);
    plain += rms_distance(bm.face(a.w_id, a.w_exp), target) / 3;
    with_prior += rms_distance(bm.face(b.w_id, b.w_exp), target) / 3;
    EXPECT_LT(a.marker_rms, b.marker_rms);  // the plain fit matches the landmarks more closely...
  }
  std::cout << "all-vertex rms: plain " << plain << ", with prior " << with_prior << "\n";
  EXPECT_LT(with_prior, 0.7 * plain);  // ...and the face worse
}

// The paper fits one identity per individual and one expression per frame
// (section 4). A subject performing five expressions, each frame turned a
// little and noisy, fitted on the landmarks: frame by frame, the noise and
// the expression pass for identity (the frames' own identities give neutral
// faces that differ from each other); one identity for all frames fits the
// markers about as well, every frame keeps it, and the expression fit for a
// given identity (Eq. 13 alone) agrees with the subject fit's frames.
TEST(Fit, OneIdentityPerSubjectFitsAllFramesAndRemovesTheIdentityJitter) {
  const FaceModel& fm = small_face();
  std::mt19937_64 rng(5);
  std::vector<Eigen::VectorXd> identities;
  const BilinearModel bm = small_bilinear(rng, &identities);
  auto weights = fit_shape;
  // A subject the model holds, captured with 0.2 mm noise per coordinate:
  // frame by frame, noise and expression pass for identity.
  const Eigen::VectorXd subject = identities[3];
  std::normal_distribution<double> noise(0, 0.02);
  std::vector<Eigen::MatrixX3d> frames;
  for (int f = 0; f < 10; ++f) {
    Eigen::MatrixX3d face = expression_face(fm, subject, weights(1 + f % 5, 0.5 + 0.05 * f));
    for (Eigen::Index v = 0; v < face.rows(); ++v)  // vertex by vertex: the noise draws in the order they always had
      for (int c = 0; c < 3; ++c) face(v, c) += noise(rng);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.05 * (f - 5), Eigen::Vector3d::UnitY()).toRotationMatrix();
    face = (face * R.transpose()).eval();
    frames.push_back(face);
  }
  FitOptions o;
  o.markers = fm.landmarks;
  o.marker_noise = 0.03;
  const SubjectFit s = fit_bilinear_subject(bm, frames, o);
  const Eigen::VectorXd neutral = bm.u_exp.row(bm.neutral_expression).transpose();
  const Eigen::MatrixX3d subject_face = bm.face(s.w_id, neutral);
  double spread = 0;
  for (const auto& w : s.frame_identities) spread += std::pow(rms_distance(bm.face(w, neutral), subject_face), 2);
  spread = std::sqrt(spread / double(frames.size()));
  std::printf("marker RMS one identity %.4f, one per frame %.4f (noise alone %.4f); per-frame identities' spread %.4f; %d rounds\n",
              s.marker_rms, s.frame_identity_marker_rms, 0.02 * std::sqrt(3.0), spread, s.iterations);
  EXPECT_LT(s.marker_rms, 1.15 * s.frame_identity_marker_rms);
  EXPECT_LT(s.marker_rms, 1.5 * 0.02 * std::sqrt(3.0));
  EXPECT_GT(spread, 0.01);  // cm: what one identity per frame lets jitter
  EXPECT_LE(s.iterations, 30);
  ASSERT_EQ(s.frames.size(), frames.size());
  for (const auto& f : s.frames) EXPECT_EQ(f.w_id, s.w_id);
  const FitResult again = fit_bilinear_expression(bm, frames[3], s.w_id, o);
  EXPECT_NEAR(again.marker_rms, s.frames[3].marker_rms, 1e-3 * s.frames[3].marker_rms + 1e-9);
  EXPECT_THROW(fit_bilinear_subject(bm, {}, o), std::invalid_argument);
  EXPECT_THROW(fit_bilinear_expression(bm, frames[0], Eigen::VectorXd::Zero(3), o), std::invalid_argument);
}

// 68 landmarks leave most of a face's shape unseen (cheeks, temples,
// forehead): a subject's identity solved once more on every vertex of its
// most neutral frames (identity_frames) comes far closer to its true shape,
// and on a thinned-out set of vertices (the node's "dense") about as close;
// the frames' expressions, still fitted on the landmarks, fit them as well.
TEST(Fit, TheIdentityOnTheWholeFaceOfTheMostNeutralFramesRecoversWhatTheLandmarksMiss) {
  const FaceModel& fm = small_face();
  std::mt19937_64 rng(7);
  std::vector<Eigen::VectorXd> identities;
  const BilinearModel bm = small_bilinear(rng, &identities);
  const Eigen::VectorXd subject = identities[5];
  std::normal_distribution<double> noise(0, 0.003);
  std::vector<Eigen::MatrixX3d> frames;
  for (int f = 0; f < 6; ++f) {  // frame 0 at rest, the others each an expression
    Eigen::MatrixX3d face = expression_face(fm, subject, fit_shape(f, 0.7));  // fit_shape(0, ·): neutral
    for (Eigen::Index v = 0; v < face.rows(); ++v)
      for (int c = 0; c < 3; ++c) face(v, c) += noise(rng);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(0.04 * (f - 3), Eigen::Vector3d::UnitY()).toRotationMatrix();
    frames.push_back((face * R.transpose()).eval());
  }
  const Eigen::MatrixX3d truth = expression_face(fm, subject, fit_shape(0, 0));
  FitOptions o;
  o.markers = fm.landmarks;
  o.marker_noise = 0.03;
  const SubjectFit landmarks_only = fit_bilinear_subject(bm, frames, o);
  o.identity_frames = 1;
  const SubjectFit whole_face = fit_bilinear_subject(bm, frames, o);
  o.identity_frames = 3;
  const SubjectFit three = fit_bilinear_subject(bm, frames, o);
  for (int v = 0; v < int(fm.n_vertices()); v += 6) o.identity_markers.push_back(v);
  const SubjectFit thinned = fit_bilinear_subject(bm, frames, o);
  // How near the identity can come to the face at rest: its best
  // expression on every vertex (the weights are known only up to the
  // model's scale between identity and expression), against the truth.
  FitOptions every_vertex;
  every_vertex.marker_noise = 0.03;
  auto at_rest = [&](const SubjectFit& s) {
    const FitResult r = fit_bilinear_expression(bm, frames[0], s.w_id, every_vertex);
    return rms_distance(bm.face(s.w_id, r.w_exp), truth);
  };
  const double before = at_rest(landmarks_only), after = at_rest(whole_face), after_three = at_rest(three),
               after_thinned = at_rest(thinned);
  std::printf("face at rest off by %.4f on the landmarks, %.4f on every vertex of 1 frame, %.4f of 3, %.4f of every 6th (cm)\n",
              before, after, after_three, after_thinned);
  EXPECT_LT(after, 0.2 * before);
  EXPECT_LT(after, 0.003);  // cm: the noise (0.03 mm a coordinate) averaged over the face
  EXPECT_LT(after_three, 0.003);
  EXPECT_LT(after_thinned, 0.003);
  // The scale between identity and expression is pinned (the first
  // expression component at the neutral's): the identity's neutral face,
  // the neutral expression's own weights, is the face at rest.
  const Eigen::VectorXd neutral = bm.u_exp.row(bm.neutral_expression).transpose();
  const double neutral_off = rms_distance(bm.face(whole_face.w_id, neutral), truth);
  std::printf("the identity's neutral face off by %.4f cm\n", neutral_off);
  EXPECT_LT(neutral_off, 0.01);
  EXPECT_LT(whole_face.marker_rms, 1.2 * landmarks_only.marker_rms);
  for (const auto& f : whole_face.frames) EXPECT_EQ(f.w_id, whole_face.w_id);
}

TEST(Tensorize, RoundTripIsSmallAgainstTheSignalAndExactForLinearFields) {
  const FaceModel& fm = small_face();
  Eigen::VectorXd smooth(Eigen::Index(fm.n_vertices())), linear(smooth.size());
  for (auto v : fm.neutral.vertices()) {
    auto p = fm.neutral.point(v);
    smooth[v.idx()] = 0.1 * std::sin(p[0]) * std::cos(0.7 * p[1]);
    linear[v.idx()] = 0.3 * p[0] - 0.2 * p[1] + 1;
  }
  // Interior vertices: away from the outline and the eye/mouth slits, where
  // the padding ring (a mean of neighbours) only approximates the field.
  std::vector<int> interior;
  for (auto v : fm.neutral.vertices())
    if (!fm.neutral.is_boundary(v)) {
      bool near = false;
      for (auto w : fm.neutral.vv_range(v)) near = near || fm.neutral.is_boundary(w);
      if (!near) interior.push_back(v.idx());
    }
  double last = INFINITY;
  for (int size : {64, 256, 1024}) {
    const UvRaster r = rasterize_uv(fm.neutral, size, size);
    EXPECT_GT(r.covered(), size_t(0.4 * size * size));
    const Eigen::VectorXd back = sample_map(fm.neutral, values_to_map(r, smooth), size, size);
    const double err = rms(back - smooth);
    EXPECT_LT(err, last) << size;  // finer maps reproduce the field better
    last = err;
    if (size >= 256) {
      EXPECT_LT(err, 0.05 * rms(smooth)) << size;
    }
    const Eigen::VectorXd back_linear = sample_map(fm.neutral, values_to_map(r, linear), size, size);
    double worst = 0;
    for (int v : interior) worst = std::max(worst, std::abs(back_linear[v] - linear[v]));
    EXPECT_LT(worst, 1e-4) << size;  // bilinear sampling of a piecewise-linear raster is exact inside
  }
  EXPECT_THROW(rasterize_uv(fm.neutral, 0, 10), std::invalid_argument);
}

TEST(Tensorize, SeamCornersAreRasterizedOnBothSides) {
  // Two triangles sharing the edge a-c, laid out as separate UV islands
  // (a and c each have two UVs, one per island).
  TriMesh m;
  auto a = m.add_vertex({0, 0, 0}), b = m.add_vertex({1, 0, 0}), c = m.add_vertex({1, 1, 0}), d = m.add_vertex({0, 1, 0});
  m.request_halfedge_texcoords2D();
  const std::map<int, TriMesh::TexCoord2D> left = {{a.idx(), {0.05, 0.1}}, {b.idx(), {0.45, 0.1}}, {c.idx(), {0.45, 0.9}}};
  const std::map<int, TriMesh::TexCoord2D> right = {{a.idx(), {0.55, 0.1}}, {c.idx(), {0.95, 0.9}}, {d.idx(), {0.55, 0.9}}};
  for (auto [f, uv] : {std::pair{m.add_face(a, b, c), left}, std::pair{m.add_face(a, c, d), right}})
    for (auto h : m.fh_range(f)) m.set_texcoord2D(h, uv.at(m.to_vertex_handle(h).idx()));
  Eigen::VectorXd values(4);
  values << 1, 2, 3, 4;
  const UvRaster r = rasterize_uv(m, 128, 128);
  const auto map = values_to_map(r, values);
  // The gap between the islands stays outside the mask.
  EXPECT_EQ(r.mask[size_t(64) * 128 + 64], 0);
  const Eigen::VectorXd back = sample_map(m, map, 128, 128);
  for (int v = 0; v < 4; ++v) EXPECT_NEAR(back[v], values[v], 0.05) << v;
}

TEST(Capture, ResamplingKeepsTheNearestFrames) {
  EXPECT_EQ(resample_frames(12, 30, 10), (std::vector<int>{0, 3, 6, 9}));
  EXPECT_EQ(resample_frames(5, 10, 30), (std::vector<int>{0, 1, 2, 3, 4}));
  const auto mm = resample_frames(270, 23.976, 10);  // Megamind.avi
  EXPECT_EQ(mm.size(), 113u);
  for (size_t k = 0; k < mm.size(); ++k) EXPECT_LE(std::abs(mm[k] / 23.976 - k / 10.0), 0.5 / 23.976 + 1e-9);
}

TEST(Capture, SyntheticCaptureIngestsAtTenFpsWithTheTrueDisplacement) {
  TempDir d;
  const FaceModel& fm = small_face();
  SyntheticCaptureOptions o;
  o.seconds = 0.5, o.fps = 30, o.video_width = 64, o.video_height = 80;
  Eigen::MatrixXd ids = Eigen::MatrixXd::Zero(2, fm.n_identity_modes());
  ids(1, 0) = 1;
  write_synthetic_captures(d.path / "caps", fm, ids, o);
  IngestOptions io;
  const IngestResult r = ingest_capture(d.path / "caps", io);
  ASSERT_EQ(r.frames.size(), 10u);  // 2 subjects × 15 frames at 30 fps -> 5 each at 10 fps
  EXPECT_EQ(r.source_frames, 30);
  EXPECT_EQ(r.frames[1].source_frame, 3);
  EXPECT_NEAR(r.frames[1].time, 0.1, 1e-12);
  EXPECT_EQ(r.frames[5].subject, "s01");
  EXPECT_FALSE(r.frames[0].thumbnail.empty());
  // The displacement ingested from float32 meshes matches the generator's.
  const CaptureFrame& f = r.frames[4];
  const Eigen::MatrixX3d neutral = identity_face(fm, ids.row(0).transpose());
  const Eigen::MatrixX3d coarse = expression_face(fm, ids.row(0).transpose(), f.expression);
  const Eigen::VectorXd truth = strain_wrinkles(fm.neutral, neutral, coarse, o.wrinkles,
                                                subject_traits(ids.row(0).transpose(), o.wrinkles.subject_variation, o.age),
                                                nullptr, skin_layout(fm), expression_face(fm, Eigen::VectorXd(), f.expression));
  EXPECT_LT((f.displacement - truth).cwiseAbs().maxCoeff(), 1e-4);
  EXPECT_LT(rms_distance(f.coarse, coarse), 1e-5);
  // Every frame carries its subject's age (the options' age: none given per subject).
  for (const CaptureFrame& fr : r.frames) EXPECT_DOUBLE_EQ(fr.age, o.age);

  // Handed to a sink as they are made (what capture.ingest does, so a long
  // capture is never held): the same frames in the same order, none kept.
  std::vector<CaptureFrame> sunk;
  const IngestResult streamed = ingest_capture(d.path / "caps", io, {}, [&](CaptureFrame&& fr) { sunk.push_back(std::move(fr)); });
  EXPECT_TRUE(streamed.frames.empty());
  EXPECT_EQ(streamed.source_frames, r.source_frames);
  ASSERT_EQ(sunk.size(), r.frames.size());
  for (size_t i = 0; i < sunk.size(); ++i) {
    EXPECT_EQ(sunk[i].subject, r.frames[i].subject) << i;
    EXPECT_EQ(sunk[i].source_frame, r.frames[i].source_frame) << i;
    EXPECT_EQ(sunk[i].coarse, r.frames[i].coarse) << i;
    EXPECT_EQ(sunk[i].displacement, r.frames[i].displacement) << i;
    EXPECT_EQ(sunk[i].expression, r.frames[i].expression) << i;
  }
  io.max_frames = 7;
  sunk.clear();
  ingest_capture(d.path / "caps", io, {}, [&](CaptureFrame&& fr) { sunk.push_back(std::move(fr)); });
  EXPECT_EQ(sunk.size(), 7u);
  io.max_frames = 0;

  // Bad inputs: a missing frame, a broken capture.yaml, a missing video.
  fs::remove(d.path / "caps" / "s00" / "coarse" / "000006.npy");
  try {
    ingest_capture(d.path / "caps", io);
    ADD_FAILURE() << "no error for a missing frame";
  } catch (const CaptureError& e) {
    EXPECT_NE(std::string(e.what()).find("frame 6"), std::string::npos) << e.what();
  }
  std::ofstream(d.path / "caps" / "s01" / "capture.yaml") << "format: furrow-capture 1\nsubject: [unclosed\n";
  EXPECT_THROW(ingest_capture(d.path / "caps" / "s01", io), CaptureError);
  fs::remove(d.path / "caps" / "s00" / "video.avi");
  try {
    ingest_capture(d.path / "caps" / "s00", io);
    ADD_FAILURE() << "no error for a missing video";
  } catch (const CaptureError& e) {
    EXPECT_NE(std::string(e.what()).find("video.avi"), std::string::npos) << e.what();
  }
}

// A subject's age in capture.yaml reaches every ingested frame; one that is
// no person's age is an error at its line; a capture without one has none.
TEST(Capture, TheAgeOfACapturesSubjectReachesItsFramesAndABadOneIsAnErrorAtItsLine) {
  TempDir d;
  const FaceModel& fm = small_face();
  SyntheticCaptureOptions o;
  o.seconds = 0.2, o.fps = 10, o.video_width = 32, o.video_height = 40;
  o.ages = {27.5, 64};
  write_synthetic_captures(d.path / "caps", fm, Eigen::MatrixXd::Zero(2, fm.n_identity_modes()), o);
  EXPECT_DOUBLE_EQ(read_capture_info(d.path / "caps" / "s00").age, 27.5);
  const IngestResult r = ingest_capture(d.path / "caps", IngestOptions{});
  ASSERT_EQ(r.frames.size(), 4u);
  EXPECT_DOUBLE_EQ(r.frames.front().age, 27.5);
  EXPECT_DOUBLE_EQ(r.frames.back().age, 64);
  EXPECT_THROW(write_synthetic_captures(d.path / "bad", fm, Eigen::MatrixXd::Zero(3, fm.n_identity_modes()), o), std::invalid_argument);
  // Two sessions per subject, 30 years apart around its age, sharing its
  // seconds: folders s00a, s00b of subject s00, the same frame budget.
  SyntheticCaptureOptions two = o;
  two.seconds = 0.4, two.sessions = 2, two.session_years = 30;
  write_synthetic_captures(d.path / "sessions", fm, Eigen::MatrixXd::Zero(2, fm.n_identity_modes()), two);
  EXPECT_EQ(read_capture_info(d.path / "sessions" / "s00a").subject, "s00");
  EXPECT_DOUBLE_EQ(read_capture_info(d.path / "sessions" / "s00a").age, 12.5);  // 27.5 - 15
  EXPECT_DOUBLE_EQ(read_capture_info(d.path / "sessions" / "s00b").age, 42.5);
  EXPECT_DOUBLE_EQ(read_capture_info(d.path / "sessions" / "s01b").age, 79);
  const IngestResult sessions = ingest_capture(d.path / "sessions", IngestOptions{});
  ASSERT_EQ(sessions.frames.size(), 8u);  // 2 subjects × 2 sessions × 0.2 s at 10 fps
  EXPECT_EQ(sessions.frames[2].subject, "s00");
  EXPECT_DOUBLE_EQ(sessions.frames[2].age, 42.5);
  // Edited by hand: a negative age, then none.
  const fs::path yaml = d.path / "caps" / "s01" / "capture.yaml";
  std::string text = furrow::test::read_text(yaml);
  const size_t at = text.find("age: 64");
  ASSERT_NE(at, std::string::npos) << text;
  std::ofstream(yaml) << text.substr(0, at) << "age: -3\n";
  try {
    read_capture_info(d.path / "caps" / "s01");
    ADD_FAILURE() << "a negative age was accepted";
  } catch (const CaptureError& e) {
    EXPECT_NE(std::string(e.what()).find("capture.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("age"), std::string::npos) << e.what();
  }
  std::ofstream(yaml) << text.substr(0, at);
  EXPECT_TRUE(std::isnan(read_capture_info(d.path / "caps" / "s01").age));
}

TEST(Capture, PlyMeshFramesIngestLikeNpyFrames) {
  TempDir d;
  const FaceModel& fm = small_face();
  SyntheticCaptureOptions o;
  o.seconds = 0.3, o.fps = 30, o.video_width = 64, o.video_height = 80;
  write_synthetic_captures(d.path / "caps", fm, Eigen::MatrixXd::Zero(1, fm.n_identity_modes()), o);
  const fs::path s00 = d.path / "caps" / "s00";
  const IngestResult from_npy = ingest_capture(s00, {});
  // The same capture with its topology and per-frame meshes as PLY files.
  CaptureInfo c = read_capture_info(s00);
  const TriMesh topo = read_mesh(s00 / c.topology);
  write_mesh(s00 / "topology.ply", topo);
  for (const std::string which : {"coarse", "detailed"}) {
    const std::string pattern = which == "coarse" ? c.coarse : c.detailed;
    fs::create_directories(s00 / (which + "_ply"));
    for (int i = 0; i < c.frames; ++i) {
      char name[32];
      std::snprintf(name, sizeof(name), pattern.c_str(), i);
      const auto xyz = read_npy_f32(s00 / name);
      const Eigen::MatrixX3d p = rows_of(Eigen::Map<const Eigen::VectorXf>(xyz.data(), Eigen::Index(xyz.size())).cast<double>());
      std::snprintf(name, sizeof(name), "%06d.ply", i);
      write_mesh(s00 / (which + "_ply") / name, mesh_with_positions(topo, p));
    }
  }
  c.topology = "topology.ply";
  c.coarse = "coarse_ply/%06d.ply";
  c.detailed = "detailed_ply/%06d.ply";
  write_capture_info(c, s00 / "capture.yaml");
  const IngestResult from_ply = ingest_capture(s00, {});
  ASSERT_EQ(from_ply.frames.size(), from_npy.frames.size());
  EXPECT_EQ(from_ply.topology.n_faces(), from_npy.topology.n_faces());
  for (size_t k = 0; k < from_npy.frames.size(); ++k) {
    EXPECT_EQ(from_ply.frames[k].coarse, from_npy.frames[k].coarse) << "frame " << k;
    EXPECT_EQ(from_ply.frames[k].displacement, from_npy.frames[k].displacement) << "frame " << k;
  }
}

TEST(Capture, PlainVideoIngestsFramesOnly) {
  const fs::path video = "/usr/share/doc/opencv-doc/examples/data/Megamind.avi";
  if (!fs::exists(video)) GTEST_SKIP() << video << " absent (apt-get install opencv-doc)";
  IngestOptions o;
  const IngestResult r = ingest_capture(video, o);
  EXPECT_EQ(r.source_frames, 270);
  EXPECT_EQ(r.frames.size(), resample_frames(270, 23.976, 10).size());
  EXPECT_EQ(r.frames[0].thumbnail.cols, 96);
  EXPECT_EQ(r.frames[0].coarse.rows(), 0);
  EXPECT_EQ(r.topology.n_vertices(), 0u);
  EXPECT_TRUE(r.damaged.empty());
}

// A real video damaged the ways downloads and disks damage them: cut in
// half, 200 bytes flipped, or not a video at all. Each says so, naming the
// file and the first bad frame; strict makes the first two errors.
TEST(Capture, ADamagedVideoSaysHowAndWhereAndStrictRefusesIt) {
  const fs::path video = "/usr/share/doc/opencv-doc/examples/data/Megamind.avi";
  if (!fs::exists(video)) GTEST_SKIP() << video << " absent (apt-get install opencv-doc)";
  TempDir d;
  std::ifstream in(video, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto write = [&](const std::string& name, const std::string& content) {
    std::ofstream(d.path / name, std::ios::binary) << content;
    return d.path / name;
  };
  const fs::path half = write("half.avi", bytes.substr(0, bytes.size() / 2));
  std::string flipped = bytes;
  std::mt19937_64 rng(3);
  for (int k = 0; k < 200; ++k) flipped[20000 + rng() % (bytes.size() - 40000)] ^= char(0xff);
  const fs::path flip = write("flip.avi", flipped);

  IngestOptions o;
  IngestResult r = ingest_capture(half, o);
  ASSERT_EQ(r.damaged.size(), 1u);
  EXPECT_EQ(r.damaged[0].stated, 270);
  EXPECT_EQ(r.damaged[0].decoded, r.source_frames);
  EXPECT_LT(r.source_frames, 200);
  EXPECT_EQ(r.damaged[0].first_bad, r.source_frames);  // cut: the frames after the last decoded one are gone
  EXPECT_NE(r.damaged[0].describe().find("half.avi: " + std::to_string(r.source_frames) + " of 270 frames decoded"),
            std::string::npos)
      << r.damaged[0].describe();

  // Flipped bytes: the decoder stops early or jumps over frames it cannot
  // decode (which of the two depends on where the bytes fall).
  r = ingest_capture(flip, o);
  ASSERT_EQ(r.damaged.size(), 1u);
  EXPECT_LT(r.damaged[0].decoded, 270);
  EXPECT_GE(r.damaged[0].first_bad, 0);
  EXPECT_LT(r.damaged[0].first_bad, 270);
  // The decoder's own complaints are counted, not left on the terminal.
  EXPECT_GT(r.damaged[0].decode_errors, 0);
  EXPECT_GE(r.damaged[0].first_error_frame, 0);
  EXPECT_NE(r.damaged[0].describe().find("decoder error"), std::string::npos) << r.damaged[0].describe();
  std::printf("%s\n%s\n", ingest_capture(half, o).damaged[0].describe().c_str(), r.damaged[0].describe().c_str());

  o.strict = true;
  for (const fs::path& f : {half, flip}) {
    try {
      ingest_capture(f, o);
      ADD_FAILURE() << "strict ingest of " << f << " did not fail";
    } catch (const CaptureError& e) {
      EXPECT_NE(std::string(e.what()).find("the first frame missing is"), std::string::npos) << e.what();
    }
  }
  try {
    ingest_capture(write("junk.avi", std::string(50000, 'x')), o);
    ADD_FAILURE() << "junk decoded";
  } catch (const CaptureError& e) {
    EXPECT_NE(std::string(e.what()).find("junk.avi: cannot open or decode the video"), std::string::npos) << e.what();
  }
}

TEST(FaceWarehouse, BlendshapeFileRoundTripsAndTruncationIsAnError) {
  TempDir d;
  const FaceModel& fm = small_face();
  BlendshapeFile bs;
  bs.vertices = int(fm.n_vertices()), bs.faces = int(fm.neutral.n_faces());
  bs.shapes.push_back(positions_of(fm.neutral));
  for (int e = 0; e < 3; ++e) bs.shapes.push_back(positions_of(fm.neutral) + rows_of(fm.expression_deltas.col(e)));
  fs::create_directories(d.path / "Tester_1" / "Blendshape");
  write_facewarehouse_bs(d.path / "Tester_1" / "Blendshape" / "shape.bs", bs);
  write_obj(d.path / "topology.obj", fm.neutral);
  FaceWarehouseOptions o;
  o.testers = {d.path / "Tester_1"};
  o.topology_obj = d.path / "topology.obj";
  const FaceModel m = load_facewarehouse(o);
  ASSERT_EQ(m.n_expressions(), 3);
  EXPECT_LT((m.expression_deltas - fm.expression_deltas.leftCols(3)).cwiseAbs().maxCoeff(), 1e-5);
  fs::resize_file(d.path / "Tester_1" / "Blendshape" / "shape.bs", 1000);
  try {
    load_facewarehouse(o);
    ADD_FAILURE() << "no error for a truncated file";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("truncated"), std::string::npos) << e.what();
  }
}

TEST(IctFaceKit, LoadsTheFaceRegionWithLandmarksAndWrinklesUnderBrowRaise) {
  const fs::path ict = shared_data() / "ict-facekit-face";
  if (!fs::exists(ict / "vertex_indices.json")) GTEST_SKIP() << ict << " absent (see README: ICT-FaceKit)";
  IctOptions o;
  o.identities = 3;
  o.expressions = {"browInnerUp_L", "browInnerUp_R", "mouthSmile_L"};
  const FaceModel m = load_ict_facekit(ict, o);
  EXPECT_EQ(m.n_vertices(), 9409u);
  EXPECT_EQ(m.n_identity_modes(), 3);
  EXPECT_EQ(m.landmarks.size(), 68u);
  EXPECT_TRUE(m.neutral.has_halfedge_texcoords2D());
  WrinkleParams prm;
  prm.fine_detail = 0;
  const Eigen::MatrixX3d p0 = positions_of(m.neutral);
  const Eigen::VectorXd d = strain_wrinkles(m.neutral, p0, expression_face(m, {}, expression_weights(m, {"browInnerUp_L", "browInnerUp_R"})), prm);
  // Forehead (above the brow landmarks) against the chin (below the lip landmarks).
  const double brow_y = m.neutral.point(TriMesh::VertexHandle(m.landmarks[19]))[1];
  const double chin_y = m.neutral.point(TriMesh::VertexHandle(m.landmarks[57]))[1];
  const double x_lo = m.neutral.point(TriMesh::VertexHandle(m.landmarks[17]))[0], x_hi = m.neutral.point(TriMesh::VertexHandle(m.landmarks[26]))[0];
  double fore = 0, chin = 0;
  for (auto v : m.neutral.vertices()) {
    auto q = m.neutral.point(v);
    if (q[0] < x_lo || q[0] > x_hi) continue;
    if (q[1] > brow_y + 0.5 && q[1] < brow_y + 5) fore = std::max(fore, std::abs(d[v.idx()]));
    if (q[1] < chin_y) chin = std::max(chin, std::abs(d[v.idx()]));
  }
  EXPECT_GT(fore, 0.02);
  EXPECT_GT(fore, 5 * chin);
  EXPECT_THROW(load_ict_facekit(ict / "missing"), std::runtime_error);
}
