// The skin the generator wrinkles, against independent expectations: face
// regions where their names say on any pose and units, the realism measure
// on analytic fields, and the generator against real captured detail (the
// figures of issue 31, docs/wrinkle-model.md), with age and identity.
#include <gtest/gtest.h>

#include "grid_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <random>

#include "base/geometry/mesh_arrays.h"
#include "base/geometry/surface_low_pass.h"
#include "nodes/stages/face_model/face_regions.h"
#include "nodes/stages/face_model/region_comparison.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "nodes/stages/face_model/region_gain_check.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "nodes/stages/wrinkles/skin_layout.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"
#include "nodes/stages/wrinkles/wrinkle_realism.h"
#include "run_furrow.h"

using namespace furrow;

namespace {

const FaceModel& face() {
  static const FaceModel m = make_procedural_face();
  return m;
}

Eigen::VectorXd weights_of(const FaceModel& m, const std::string& entry) { return expression_from_entry(m, entry); }

const char* kRaise = "browInnerUp_L+browInnerUp_R+browOuterUp_L+browOuterUp_R";
const char* kFrown = "browDown_L+browDown_R";
const char* kSmile = "mouthSmile_L+mouthSmile_R";

// One subject's true wrinkles for an expression entry at an age.
Eigen::VectorXd truth(const Eigen::VectorXd& w_id, const std::string& expression, double age) {
  const FaceModel& m = face();
  static const SkinLayout layout = skin_layout(m);
  const WrinkleParams prm;
  const Eigen::MatrixX3d neutral = identity_face(m, w_id);
  const Eigen::MatrixX3d expr = expression == "neutral" ? neutral : expression_face(m, w_id, weights_of(m, expression));
  const Eigen::MatrixX3d mean_expr = expression == "neutral" ? positions_of(m.neutral)
                                                              : expression_face(m, Eigen::VectorXd(), weights_of(m, expression));
  return strain_wrinkles(m.neutral, neutral, expr, prm, subject_traits(w_id, prm.subject_variation, age), nullptr, layout, mean_expr);
}

WrinkleRealism realism(const Eigen::VectorXd& d) {
  return measure_wrinkle_realism(triangles_of(face().neutral), positions_of(face().neutral), face().landmarks, d, 10.0);
}

Eigen::VectorXd random_identity(int seed) {
  std::mt19937_64 rng{uint64_t(seed)};
  std::normal_distribution<double> normal(0, 1);
  Eigen::VectorXd w(face().n_identity_modes());
  for (Eigen::Index k = 0; k < w.size(); ++k) w[k] = normal(rng);
  return w;
}

double correlation(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  const Eigen::ArrayXd x = a.array() - a.mean(), y = b.array() - b.mean();
  return (x * y).sum() / std::sqrt(x.square().sum() * y.square().sum());
}

}  // namespace

TEST(FaceRegions, SitWhereTheirNamesSayInAnyPoseAndUnits) {
  const FaceModel& m = face();
  const Eigen::MatrixX3d p = positions_of(m.neutral);
  const FaceRegions r = face_regions(p, m.landmarks);
  ASSERT_EQ(r.weights.cols(), Eigen::Index(region_names().size()));
  EXPECT_NEAR(r.iod, 6.4, 0.1);  // the procedural eyes sit at x = ±3.2 cm
  EXPECT_GE(r.weights.minCoeff(), 0.0);
  EXPECT_LE(r.weights.maxCoeff(), 1.0);
  auto lm = [&](int i) { return p.row(m.landmarks[size_t(i)]); };
  for (const std::string& name : region_names()) {
    const Eigen::VectorXd w = r.weights.col(r.index(name));
    int core = 0;
    for (Eigen::Index v = 0; v < w.size(); ++v) {
      if (w[v] < 0.99) continue;
      ++core;
      const double x = p(v, 0), y = p(v, 1);
      // +x is the subject's left; landmark 45 the left eye's outer corner, 36 the right's.
      if (name == "forehead") EXPECT_GT(y, lm(19).y()) << v;
      if (name == "glabella") EXPECT_LT(std::abs(x), std::abs(lm(22).x())) << v;
      if (name == "crows_feet_L") EXPECT_GT(x, lm(45).x()) << v;
      if (name == "crows_feet_R") EXPECT_LT(x, lm(36).x()) << v;
      if (name == "under_eye_L") EXPECT_TRUE(x > 0 && y < lm(46).y()) << v;
      // The procedural face's nasolabial groove runs from (1.4, -2.6) to (2.9, -5.8) cm.
      if (name == "nasolabial_L") EXPECT_LT(distance_to_segment({x, y}, {{1.4, -2.6}, {2.9, -5.8}}), 0.8) << v;
      if (name == "chin") EXPECT_LT(y, lm(57).y()) << v;
    }
    EXPECT_GT(core, 20) << name << " has no core";
  }
  // The same face in millimetres, turned and moved: the same weights.
  const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 1, 0.1).normalized()).toRotationMatrix();
  const Eigen::MatrixX3d moved = ((10.0 * p) * turn.transpose()).rowwise() + Eigen::RowVector3d(30, -5, 12);
  const FaceRegions r2 = face_regions(moved, m.landmarks);
  EXPECT_LT((r2.weights - r.weights).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(r2.iod, 10 * r.iod, 1e-9);
  EXPECT_THROW(face_regions(p, {1, 2, 3}), std::invalid_argument);
}

TEST(WrinkleRealism, MeasuresKnownLinesSpacingDepthAndRegularity) {
  // 1 mm between vertices: a 7 mm sine drawn linearly between them keeps
  // its RMS within a few per cent (at the default 2 mm, 0.77 of it).
  const FaceModel m = make_procedural_face({216});
  const Eigen::MatrixX3d p = positions_of(m.neutral);
  auto realism = [&](const Eigen::VectorXd& d) {
    return measure_wrinkle_realism(triangles_of(m.neutral), p, m.landmarks, d, 10.0);
  };
  // Straight horizontal lines 7 mm apart, 0.1 mm deep (RMS 0.1/√2 mm).
  // Lines across the measure's frame (frontal, so its distances are those
  // of the face seen from the front: on the forehead, which slopes back, a
  // few per cent below distances along the skin).
  const FaceRegions r = face_regions(p, m.landmarks);
  Eigen::VectorXd lines(p.rows()), broken(p.rows());
  for (Eigen::Index v = 0; v < p.rows(); ++v) {
    const double x = r.frame(v, 0) * r.iod, y = r.frame(v, 1) * r.iod;
    lines[v] = 0.01 * std::sin(2 * M_PI * y / 0.7);
    // The same lines changing sign every 10 mm along their length: shifted
    // 10 mm along the line, the map is its own negative.
    broken[v] = lines[v] * std::cos(2 * M_PI * x / 2.0);
  }
  const WrinkleRealism a = realism(lines);
  EXPECT_NEAR(a.forehead_spacing_mm, 7.0, 0.3);
  EXPECT_GT(a.forehead_regularity, 0.9);
  EXPECT_NEAR(a.region_rms_mm.at("forehead"), 0.1 / std::sqrt(2.0), 0.006);
  EXPECT_NEAR(a.region_rms_mm.at("glabella"), 0.1 / std::sqrt(2.0), 0.006);
  const WrinkleRealism b = realism(broken);
  EXPECT_LT(b.forehead_regularity, -0.8);
  // A smooth field (a shape, not detail) is removed by the band-pass.
  Eigen::VectorXd smooth(p.rows());
  for (Eigen::Index v = 0; v < p.rows(); ++v) smooth[v] = 0.05 * std::sin(2 * M_PI * p(v, 1) / 12.0);
  EXPECT_LT(realism(smooth).face_rms_mm, 0.05 * 10 * 0.05);
  EXPECT_TRUE(std::isnan(realism(Eigen::VectorXd::Zero(p.rows())).forehead_spacing_mm));
}

// The figures real captured detail gives (ten young adults, 20 expressions
// each, band-passed maps at about 1 mm per texel; issue 31): forehead lines
// 7.2 ± 1.6 mm apart with a shifted self-correlation of 0.29 ± 0.17, the
// frown's glabella 0.096 ± 0.036 mm RMS, the smile's nasolabial region
// 0.058 ± 0.018, the skin at rest 0.04-0.07. The generator at age 30, the
// mean face and four random subjects, must lie in the issue's bands.
TEST(Wrinkles, TheGeneratorsTruthLooksLikeRealCapturedDetail) {
  std::vector<Eigen::VectorXd> subjects = {Eigen::VectorXd::Zero(face().n_identity_modes())};
  for (int s = 1; s <= 4; ++s) subjects.push_back(random_identity(s));
  double glabella = 0, nasolabial = 0;
  for (size_t s = 0; s < subjects.size(); ++s) {
    SCOPED_TRACE("subject " + std::to_string(s));
    const WrinkleRealism raise = realism(truth(subjects[s], kRaise, 30));
    EXPECT_GE(raise.forehead_spacing_mm, 6.0);
    EXPECT_LE(raise.forehead_spacing_mm, 10.0);
    EXPECT_LE(raise.forehead_regularity, 0.6);
    EXPECT_GT(raise.region_rms_mm.at("forehead"), 0.05);
    const double g = realism(truth(subjects[s], kFrown, 30)).region_rms_mm.at("glabella");
    EXPECT_GE(g, 0.05);
    EXPECT_LE(g, 0.15);
    const WrinkleRealism smile = realism(truth(subjects[s], kSmile, 30));
    for (const char* side : {"nasolabial_L", "nasolabial_R"}) {
      EXPECT_GE(smile.region_rms_mm.at(side), 0.03) << side;
      EXPECT_LE(smile.region_rms_mm.at(side), 0.10) << side;
    }
    EXPECT_GE(realism(truth(subjects[s], "neutral", 30)).face_rms_mm, 0.02);
    glabella += g / double(subjects.size());
    nasolabial += 0.5 * (smile.region_rms_mm.at("nasolabial_L") + smile.region_rms_mm.at("nasolabial_R")) / double(subjects.size());
  }
  // On average within a standard deviation and a half of the real means.
  EXPECT_NEAR(glabella, 0.096, 1.5 * 0.036);
  EXPECT_NEAR(nasolabial, 0.058, 1.5 * 0.018);
}

// A smile folds the cheek into one crease along the nasolabial line, not a
// row of ripples: across the fold, the profile has one deep trough.
TEST(Wrinkles, ASmileMakesOneNasolabialCrease) {
  const FaceModel& m = face();
  const Eigen::VectorXd d = truth(Eigen::VectorXd::Zero(m.n_identity_modes()), kSmile, 35);
  const FaceRegions r = face_regions(positions_of(m.neutral), m.landmarks);
  // Vertices near the middle of the left crease line, binned by their signed
  // distance across it (IOD), from 0.3 inside to 0.3 outside.
  const CreaseLine& line = r.nasolabial[0];
  const Eigen::Vector2d along = (line.to - line.from).normalized(), across(-along.y(), along.x());
  const Eigen::Vector2d mid = 0.5 * (line.from + line.to);
  constexpr int kBins = 24;
  std::vector<double> sum(kBins, 0), count(kBins, 0);
  for (Eigen::Index v = 0; v < d.size(); ++v) {
    const Eigen::Vector2d q = r.frame.row(v).transpose() - mid;
    if (std::abs(q.dot(along)) > 0.08) continue;
    const int bin = int(std::floor((q.dot(across) + 0.3) / 0.6 * kBins));
    if (bin < 0 || bin >= kBins) continue;
    sum[size_t(bin)] += d[v], count[size_t(bin)] += 1;
  }
  std::vector<double> profile;
  for (int b = 0; b < kBins; ++b) profile.push_back(count[size_t(b)] ? sum[size_t(b)] / count[size_t(b)] : 0);
  const auto deepest = std::min_element(profile.begin(), profile.end());
  const int at = int(deepest - profile.begin());
  EXPECT_NEAR(at, kBins / 2, 2) << "the trough lies on the crease line";
  // Troughs (local minima below a third of the deepest) other than the crease's.
  int others = 0;
  for (int b = 1; b + 1 < kBins; ++b)
    if (std::abs(b - at) > 2 && profile[size_t(b)] < profile[size_t(b - 1)] && profile[size_t(b)] < profile[size_t(b + 1)] &&
        profile[size_t(b)] < *deepest / 3)
      ++others;
  EXPECT_EQ(others, 0);
}

TEST(Wrinkles, AgeDeepensTheWrinklesAndTheDetailAtRest) {
  const Eigen::VectorXd w = random_identity(7);
  double last_raise = 0, last_rest = 0;
  for (double age : {20.0, 35.0, 50.0, 65.0, 80.0}) {
    const double raise = realism(truth(w, kRaise, age)).region_rms_mm.at("forehead");
    const double rest = realism(truth(w, "neutral", age)).face_rms_mm;
    EXPECT_GT(raise, last_raise * 1.05) << age;
    EXPECT_GT(rest, last_rest * 1.05) << age;
    last_raise = raise, last_rest = rest;
  }
  const AgeEffect young = age_effect(20), reference = age_effect(kReferenceAge), old = age_effect(80);
  EXPECT_DOUBLE_EQ(reference.dynamic_depth, 1.0);
  EXPECT_LT(young.dynamic_depth, 1.0);
  EXPECT_GT(old.dynamic_depth, 1.0);
  EXPECT_LT(old.strain_threshold, young.strain_threshold);
}

// Different people wrinkle differently, and alike people alike: the truth a
// model can learn is a smooth function of identity.
TEST(Wrinkles, SubjectsWrinkleDifferentlyAndSmoothlyInIdentity) {
  const Eigen::VectorXd a = random_identity(11), b = random_identity(12);
  const Eigen::VectorXd da = truth(a, kRaise, 35), db = truth(b, kRaise, 35);
  EXPECT_LT(correlation(da, db), 0.8);
  const Eigen::VectorXd near = a + 0.05 * (b - a);
  EXPECT_GT(correlation(da, truth(near, kRaise, 35)), 0.95);
  // Traits move little for a small change of identity.
  const SubjectTraits ta = subject_traits(a, 0.3), tn = subject_traits(near, 0.3);
  EXPECT_LT(std::abs(ta.depth - tn.depth), 0.05);
  EXPECT_LT((ta.pattern_offset - tn.pattern_offset).norm(), 0.1);
}

// What makes a new face's wrinkles learnable from other people's: the lines
// lie on the same skin for everyone (the pattern's own compression places
// them), so the mean of seven other subjects' wrinkles for an expression
// already keeps most of an eighth's depth; what differs (depth, sharpness,
// asymmetry, where lines break, the static detail) is a smooth function of
// identity for the learning to add. Measured 0.90; 0.67 with the pattern
// shifted by 0.25 wavelength per unit of identity and the spacing changing
// with age; 0.13 with each subject's own compression placing its crests.
TEST(Wrinkles, OtherPeoplesWrinklesForAnExpressionKeepMostOfANewFacesDepth) {
  const char* exprs[] = {kRaise, kFrown, kSmile, "eyeSquint_L+eyeSquint_R+cheekSquint_L+cheekSquint_R"};
  constexpr int kSubjects = 8;
  double kept = 0;
  int n = 0;
  for (const char* e : exprs) {
    std::vector<Eigen::VectorXd> t;
    for (int s = 0; s < kSubjects; ++s) t.push_back(truth(random_identity(100 + s), e, 35));
    for (int s = 0; s < kSubjects; ++s) {
      Eigen::VectorXd mean = Eigen::VectorXd::Zero(t[0].size());
      for (int o = 0; o < kSubjects; ++o)
        if (o != s) mean += t[size_t(o)] / (kSubjects - 1);
      kept += mean.dot(t[size_t(s)]) / t[size_t(s)].squaredNorm(), ++n;
    }
  }
  std::printf("the mean of 7 other subjects keeps %.3f of an eighth's depth\n", kept / n);
  EXPECT_GT(kept / n, 0.6);
  EXPECT_LT(kept / n, 0.95) << "the subjects should still differ";
}

// map.region_gain through the CLI on a brow raise's and a frown's truth
// (their maps, 256²): gain g scales a region's core by g (within 5%), and
// away from every region and its soft border nothing changes (within 2%
// of the region's RMS); an unknown region is an error at validate.
TEST(RegionGain, ScalesARegionsWrinklesAndLeavesTheRestAlone) {
  furrow::test::TempDir d;
  d.write("g.yaml", R"(nodes:
  face: {type: face.procedural, params: {rows: 108}}
  wrinkles:
    type: face.wrinkles
    in: {model: face.model}
    params: {expressions: [browInnerUp_L, browInnerUp_R, browOuterUp_L, browOuterUp_R, browDown_L=0.7, browDown_R=0.7], fine_detail: 0}
  map: {type: tensor.from_mesh, in: {mesh: wrinkles.coarse}, params: {size: 256}}
  gained: {type: map.region_gain, in: {map: map.map, model: face.model}, params: {gains: {forehead: 2, glabella: 0}}}
  plain: {type: tensor.to_mesh, in: {mesh: wrinkles.coarse, map: map.map}, params: {property: plain}}
  both: {type: tensor.to_mesh, in: {mesh: plain.mesh, map: gained.map}, params: {property: gained}}
  # The same as a sequence of one frame, measured by mesh.region_gain_check.
  exprs:
    type: face.expression_set
    in: {model: face.model}
    params: {expressions: [browInnerUp_L=1+browInnerUp_R=1+browOuterUp_L=1+browOuterUp_R=1+browDown_L=0.7+browDown_R=0.7]}
  seq_wrinkles: {type: face.wrinkles, foreach: expression, in: {model: face.model, expression: exprs.expressions}, params: {fine_detail: 0}}
  seq_maps: {type: tensor.from_mesh, foreach: mesh, in: {mesh: seq_wrinkles.coarse}, params: {size: 256}}
  seq_gained: {type: map.region_gain, foreach: map, in: {map: seq_maps.map, model: face.model}, params: {gains: {forehead: 2, glabella: 0}}}
  seq_plain: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: seq_wrinkles.coarse, map: seq_maps.map}}
  seq_both: {type: tensor.to_mesh, foreach: [mesh, map], in: {mesh: seq_wrinkles.coarse, map: seq_gained.map}}
  checked:
    type: mesh.region_gain_check
    in: {before: seq_plain.mesh, after: seq_both.mesh, model: face.model}
    params: {gains: {forehead: 2, glabella: 0}, property: displacement}
outputs:
  both: {from: both.mesh, file: both.ply}
  check: checked.metrics
)");
  auto r = furrow::test::sh("run g.yaml --out O --cache c", d.path);
  ASSERT_EQ(r.code, 0) << r.out;
  VertexScalars props;
  read_mesh(d.path / "O" / "both.ply", {}, nullptr, &props);
  ASSERT_TRUE(props.count("plain") && props.count("gained"));
  const FaceModel& m = face();
  const FaceRegions reg = face_regions(positions_of(m.neutral), m.landmarks);
  auto rms_where = [&](const std::vector<double>& v, const std::function<bool(Eigen::Index)>& in) {
    double s = 0, n = 0;
    for (Eigen::Index i = 0; i < Eigen::Index(v.size()); ++i)
      if (in(i)) s += v[size_t(i)] * v[size_t(i)], n += 1;
    return std::sqrt(s / std::max(n, 1.0));
  };
  const auto& plain = props["plain"];
  const auto& gained = props["gained"];
  std::vector<double> change(plain.size());
  for (size_t i = 0; i < plain.size(); ++i) change[i] = gained[i] - plain[i];
  auto core = [&](const char* name) { return [&, c = reg.index(name)](Eigen::Index i) { return reg.weights(i, c) > 0.999; }; };
  const double forehead = rms_where(plain, core("forehead"));
  ASSERT_GT(forehead, 1e-4);
  EXPECT_NEAR(rms_where(gained, core("forehead")) / forehead, 2.0, 0.1);
  const double glabella = rms_where(plain, core("glabella"));
  ASSERT_GT(glabella, 1e-4);
  EXPECT_LT(rms_where(gained, core("glabella")), 0.05 * glabella);
  // Outside: no region's weight, and at least one border band (0.08 IOD) from every region.
  auto outside = [&](Eigen::Index i) {
    for (const char* name : {"forehead", "glabella"}) {
      const int c = reg.index(name);
      for (Eigen::Index j = 0; j < reg.weights.rows(); ++j)
        if (reg.weights(j, c) > 0 && (reg.frame.row(j) - reg.frame.row(i)).norm() < reg.border) return false;
    }
    return true;
  };
  EXPECT_LT(rms_where(change, outside), 0.02 * forehead);
  std::printf("forehead x%.3f, glabella x%.3f, outside change %.4f of the forehead's RMS\n",
              rms_where(gained, core("forehead")) / forehead, rms_where(gained, core("glabella")) / glabella,
              rms_where(change, outside) / forehead);
  // The node that identities.yaml measures with says the same.
  const auto metrics = furrow::test::read_json(d.path / "O" / "metrics.json");
  const double node_error = metrics.at("gain_error").get<double>();
  const double node_leakage = metrics.at("leakage").get<double>();
  EXPECT_LT(node_error, 0.05) << metrics;
  EXPECT_LT(node_leakage, 0.02) << metrics;
  EXPECT_NEAR(node_error, std::abs(rms_where(gained, core("forehead")) / forehead / 2 - 1), 0.05) << metrics;
  std::printf("mesh.region_gain_check: gain_error %.4f, leakage %.4f\n", node_error, node_leakage);
  d.write("bad.yaml", furrow::test::read_text(d.path / "g.yaml").replace(
                          furrow::test::read_text(d.path / "g.yaml").find("glabella: 0"), 11, "glabela: 0"));
  auto bad = furrow::test::sh("validate bad.yaml", d.path);
  EXPECT_EQ(bad.code, 2) << bad.out;
  EXPECT_NE(bad.out.find("no face region 'glabela'"), std::string::npos) << bad.out;
  EXPECT_NE(bad.out.find("bad.yaml:"), std::string::npos) << bad.out;
}

// check_region_gain on analytic cases: the exact gain field leaves no error
// and no leakage; a core scaled 5% too much is an error of 0.05; a known
// change outside is reported as its RMS over the cores' RMS.
TEST(RegionGain, TheCheckMeasuresScalingAndLeakageExactly) {
  const FaceModel& m = face();
  const FaceRegions reg = face_regions(positions_of(m.neutral), m.landmarks);
  const std::vector<std::pair<std::string, double>> gains = {{"forehead", 2}, {"chin", 0}, {"cheek_L", 1}};
  std::mt19937_64 rng{5};
  std::normal_distribution<double> normal(0, 1);
  Eigen::VectorXd before(reg.weights.rows());
  for (Eigen::Index v = 0; v < before.size(); ++v) before[v] = 0.01 * normal(rng);
  const Eigen::VectorXd field = region_gain_field(reg, gains);
  const Eigen::VectorXd exact = before.cwiseProduct(field);
  RegionGainCheck c = check_region_gain(reg, gains, before, exact);
  ASSERT_EQ(c.regions.size(), 2u);  // cheek_L's gain 1 is no change
  EXPECT_NEAR(c.regions[0].ratio, 2.0, 1e-12);
  EXPECT_NEAR(c.regions[1].ratio, 0.0, 1e-12);
  EXPECT_LT(c.gain_error, 1e-12);
  EXPECT_LT(c.leakage, 1e-12);
  EXPECT_GT(c.outside_vertices, before.size() / 3);
  // The forehead's core 2.1 times: error 0.05.
  Eigen::VectorXd over = exact;
  const int fh = reg.index("forehead");
  for (Eigen::Index v = 0; v < over.size(); ++v)
    if (reg.weights(v, fh) >= 1 - 1e-9) over[v] = 2.1 * before[v];
  EXPECT_NEAR(check_region_gain(reg, gains, before, over).gain_error, 0.05, 1e-9);
  // 0.001 added at every outside vertex against cores of RMS r: leakage 0.001 / r.
  Eigen::VectorXd leaked = exact;
  double core_sum = 0;
  int core_n = 0;
  for (Eigen::Index v = 0; v < leaked.size(); ++v) {
    const double wf = reg.weights(v, fh), wc = reg.weights(v, reg.index("chin"));
    if (wf <= 1e-9 && wc <= 1e-9) leaked[v] += 0.001;
    if ((wf >= 1 - 1e-9 && wc <= 1e-9) || (wc >= 1 - 1e-9 && wf <= 1e-9)) core_sum += before[v] * before[v], ++core_n;
  }
  EXPECT_NEAR(check_region_gain(reg, gains, before, leaked).leakage, 0.001 / std::sqrt(core_sum / core_n), 1e-9);
  EXPECT_THROW(check_region_gain(reg, {{"temple", 2}}, before, exact), std::invalid_argument);
  EXPECT_THROW(check_region_gain(reg, gains, before.head(10), exact), std::invalid_argument);
}

// Transferred wrinkles against the truth per region (region_comparison.h):
// a result half as deep as a forehead-only truth keeps 0.5 of it there and
// puts nothing outside the forehead; the same with a constant offset over
// the whole face has exactly that offset as its RMS outside.
TEST(RegionComparison, KeptDepthPerRegionAndWhatLandsOutsideTheWrinkledRegions) {
  const FaceModel m = make_procedural_face({60});
  const Eigen::MatrixX3d p = identity_face(m, Eigen::VectorXd::Zero(m.n_identity_modes()));
  const FaceRegions r = face_regions(p, m.landmarks);
  const Eigen::VectorXd truth = 0.01 * r.weights.col(r.index("forehead"));
  const RegionComparison half = compare_by_region(0.5 * truth, truth, r);
  const int forehead = half.index("forehead");
  ASSERT_GE(forehead, 0);
  EXPECT_NEAR(half.kept[forehead], 0.5, 1e-12);
  EXPECT_TRUE(half.wrinkled[size_t(forehead)]);
  EXPECT_FALSE(half.wrinkled[size_t(half.index("chin"))]);
  EXPECT_EQ(half.outside_rms, 0.0);
  EXPECT_EQ(half.outside_ratio, 0.0);
  EXPECT_EQ(half.truth_outside_ratio, 0.0);
  const RegionComparison offset = compare_by_region(0.5 * truth + Eigen::VectorXd::Constant(truth.size(), 0.002), truth, r);
  EXPECT_NEAR(offset.outside_rms, 0.002, 1e-15);
  EXPECT_GT(offset.outside_ratio, 0.2);  // 0.002 against about 0.007 inside
  EXPECT_LT(offset.outside_ratio, 0.4);
  EXPECT_THROW(compare_by_region(truth.head(10), truth, r), std::invalid_argument);
}

// Inside and outside by vertex (region_comparison.h): ripples in a disc of
// a flat square, nothing elsewhere; every vertex of the disc is inside
// (between two furrows too), the far corners are not, and a constant c
// added everywhere reads outside as c over the ripples' RMS inside.
TEST(RegionComparison, WrinkledVerticesAndTheRmsOutsideThem) {
  const auto g = furrow::testing::grid_mesh(81);
  Eigen::VectorXd ripples = Eigen::VectorXd::Zero(g.V.rows());
  std::vector<bool> in_disc(size_t(g.V.rows()));
  for (Eigen::Index v = 0; v < g.V.rows(); ++v) {
    const double x = g.V(v, 0) - 0.5, y = g.V(v, 1) - 0.5;
    in_disc[size_t(v)] = x * x + y * y < 0.2 * 0.2;
    if (in_disc[size_t(v)]) ripples[v] = 0.01 * std::cos(2 * M_PI * g.V(v, 1) / 0.05);
  }
  const SurfaceLowPass local(g.F, g.V, 0.02);
  const std::vector<bool> inside = wrinkled_vertices(local, ripples, 0.1);
  int disc_inside = 0, disc = 0;
  for (size_t v = 0; v < inside.size(); ++v) disc += in_disc[v], disc_inside += in_disc[v] && inside[v];
  EXPECT_GT(double(disc_inside), 0.97 * disc);
  EXPECT_FALSE(inside[0]);
  EXPECT_FALSE(inside.back());
  EXPECT_EQ(outside_over_inside(ripples, in_disc), 0.0);
  const Eigen::VectorXd offset = ripples.array() + 0.001;
  // Inside: RMS of 0.01·cos + 0.001 = sqrt(0.01²/2 + 0.001²).
  EXPECT_NEAR(outside_over_inside(offset, in_disc), 0.001 / std::sqrt(0.5e-4 + 1e-6), 2e-3);
  EXPECT_THROW(outside_over_inside(ripples.head(5), in_disc), std::invalid_argument);
}

