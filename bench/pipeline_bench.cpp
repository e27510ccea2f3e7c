// `make bench`, pipeline: the latency of one animation frame through the
// whole of section 6 once the per-target setup is done, for procedural
// targets of about 500, 10k and 30k vertices: Eq. 11 (the reference given
// the frame's expression), the fit (Eq. 12-13), WEN + decoder (64² maps),
// S^_e and S^_{e+w}, and the wrinkle transfer (Eq. 15). The networks are
// the real architectures with one epoch of training on random data: their
// cost does not depend on what they learnt.
//
// Then the real-time path (nodes/stages/transfer/realtime_wrinkles.h) on the 10k
// target, side by side with the full path on the same 30 frames of one
// expression rising and falling: the WEN input from the frame's expression
// weight (the fits of the neutral and the full expression, made once,
// blended), the networks restored once (LoadedWen, LoadedVae), the map onto
// the target through one precomputed sparse operator, Eq. 15 in its
// per-triangle closed form. One line, `real-time path: ...`, with both
// paths' frames per second and how far the real-time wrinkles are from the
// full path's.
#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <random>

#include "nodes/stages/bilinear/bilinear_model.h"
#include "nodes/stages/bilinear/fit.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "nodes/stages/learning/vae_training.h"
#include "nodes/stages/learning/wen.h"
#include "base/geometry/mesh_arrays.h"
#include "base/geometry/surface_locator.h"
#include "nodes/stages/tensorize/uv_map.h"
#include "base/geometry/vertex_normals.h"
#include "nodes/stages/transfer/expression_transfer.h"
#include "nodes/stages/transfer/realtime_wrinkles.h"
#include "nodes/stages/transfer/wrinkle_transfer.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"
#include "bench_targets.h"

using namespace furrow;
using Clock = std::chrono::steady_clock;

namespace {

double seconds_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The bilinear model of the reference: 20 random identities, each neutral
// and with every expression at full weight.
BilinearModel reference_bilinear(const FaceModel& ref) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01(0, 1);
  FaceTensor t;
  t.identities = 20, t.expressions = 1 + ref.n_expressions();
  t.faces.resize(3 * Eigen::Index(ref.n_vertices()), t.identities * t.expressions);
  t.expression_names.push_back("neutral");
  for (auto& n : ref.expression_names) t.expression_names.push_back(n);
  for (int i = 0; i < t.identities; ++i) {
    Eigen::VectorXd w_id(ref.n_identity_modes());
    for (Eigen::Index k = 0; k < w_id.size(); ++k) w_id[k] = 0.5 * ref.identity_sigma * n01(rng);
    for (int j = 0; j < t.expressions; ++j) {
      Eigen::VectorXd w_exp = Eigen::VectorXd::Zero(ref.n_expressions());
      if (j) w_exp[j - 1] = 1;
      t.faces.col(i * t.expressions + j) = stacked_of(expression_face(ref, w_id, w_exp));
    }
  }
  return build_bilinear_model(t, 20, 25, 0);
}

// The wrinkle of T'_{e+w} over T'_e, along T'_e's normals: what both paths
// are compared by.
Eigen::VectorXd wrinkle_along_normals(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& coarse, const Eigen::MatrixX3d& wrinkled) {
  return (vertex_normals(F, coarse).cwiseProduct(wrinkled - coarse)).rowwise().sum();
}

struct RealTime {
  long vertices = 0;
  int map_size = 0;
  double fps = 0, full_fps = 0, off = 0, transfer_off = 0, input_off = 0, setup = 0;
};

// The real-time comparison's scene: a 138-row target, both registrations,
// and 30 frames of the expression rising and falling.
struct RealTimeScene {
  RealTimeScene(const FaceModel& ref, const Eigen::MatrixX3i& rF, const Eigen::MatrixX3d& ref_n, const BilinearModel& bilinear,
                const FitOptions& fo, const Eigen::VectorXd& w_exp)
      : rF(rF), ref_n(ref_n), bilinear(bilinear), fo(fo), target(bench::make_target(138, ref, w_exp)),
        registered(register_nonrigid(rF, ref_n, target.F, target.neutral, reference_to_target(target))), reference_dt(rF, ref_n),
        wt(target.F, target.neutral, rF, ref_n, target.to_reference) {
    wt.keep_reference_low_frequencies(kReferenceLowFrequencyLength);  // as transfer.wrinkles does
    for (int f = 0; f < kFrames; ++f) {
      weight.push_back(0.5 - 0.5 * std::cos(2 * M_PI * f / kFrames));
      shapes.push_back(target.neutral + weight.back() * (target.expression - target.neutral));
    }
  }
  static std::vector<std::pair<int, int>> reference_to_target(const bench::Target& t) {
    std::vector<std::pair<int, int>> out;
    for (auto [tv, rv] : t.to_reference) out.push_back({rv, tv});
    return out;
  }
  static Eigen::MatrixXf features(const FitResult& f) {
    Eigen::MatrixXf x(1, f.w_id.size() + f.w_exp.size());
    x << f.w_id.transpose().cast<float>(), f.w_exp.transpose().cast<float>();
    return x;
  }
  FitResult fit_of(const Eigen::MatrixX3d& te) const {
    const Eigen::MatrixX3d s_tilde_e = registered_expression({target.F, target.neutral}, te, registered.positions);
    return fit_bilinear(bilinear, extended_transfer(reference_dt, {rF, ref_n}, registered.positions, s_tilde_e).positions, fo);
  }

  static constexpr int kFrames = 30;
  const Eigen::MatrixX3i& rF;
  const Eigen::MatrixX3d& ref_n;
  const BilinearModel& bilinear;
  const FitOptions& fo;
  const bench::Target target;
  const Registration registered;
  const DeformationTransfer reference_dt;
  WrinkleTransfer wt;
  std::vector<Eigen::MatrixX3d> shapes;
  std::vector<double> weight;
};

// The full path, every frame as lib/wrinkle_target.yaml computes it.
struct FullPath {
  std::vector<Eigen::VectorXd> wrinkles;
  std::vector<Eigen::MatrixXf> features;
  std::vector<std::vector<float>> maps;  // for the transfer alone
  double fps = 0;
};
FullPath full_path(const RealTimeScene& sc, const FaceModel& ref, const TrainedVae& vae, const TrainedWen& wen) {
  FullPath out;
  TriangleTransforms previous;
  const auto t0 = Clock::now();
  for (int f = 0; f < sc.kFrames; ++f) {
    const FitResult fit = sc.fit_of(sc.shapes[size_t(f)]);
    out.features.push_back(RealTimeScene::features(fit));
    const std::vector<float>& map = out.maps.emplace_back(vae_decode(vae, wen_predict(wen, out.features.back())));
    const Eigen::MatrixX3d hat_e = sc.bilinear.face(fit.w_id, fit.w_exp);
    const Eigen::MatrixX3d hat_ew = displace_along_normals(ref.neutral, hat_e, sample_map(ref.neutral, map, vae.arch.size, vae.arch.size));
    const Eigen::MatrixX3d x = sc.wt.frame(sc.shapes[size_t(f)], hat_e, hat_ew, previous, kPaperTemporalLambda, &previous);
    out.wrinkles.push_back(wrinkle_along_normals(sc.target.F, sc.shapes[size_t(f)], x));
  }
  out.fps = sc.kFrames / seconds_since(t0);
  return out;
}

RealTime real_time_path(const FaceModel& ref, const Eigen::MatrixX3i& rF, const Eigen::MatrixX3d& ref_n, const BilinearModel& bilinear,
                        const TrainedVae& vae, const TrainedWen& wen, const FitOptions& fo, const Eigen::VectorXd& w_exp) {
  const RealTimeScene sc(ref, rF, ref_n, bilinear, fo, w_exp);
  const int frames = sc.kFrames;
  const FullPath full = full_path(sc, ref, vae, wen);

  // The real-time path: once per target, the WEN input at the expression's
  // two ends, the networks, the map-to-target operator.
  auto t0 = Clock::now();
  const Eigen::MatrixXf x0 = RealTimeScene::features(sc.fit_of(sc.target.neutral)), x1 = RealTimeScene::features(sc.fit_of(sc.target.expression));
  const LoadedWen loaded_wen(wen);
  const LoadedVae loaded_vae(vae);
  const RealtimeWrinkleTransfer rt(ref.neutral, ref_n, vae.arch.size, sc.target.F, sc.wt.on_reference(ref_n));
  const double setup = seconds_since(t0);
  std::vector<Eigen::VectorXd> fast_wrinkles;
  Eigen::VectorXd wrinkle;
  double input_error = 0, input_norm = 0;
  const int rounds = 5;  // the frames five times over: a steadier rate
  t0 = Clock::now();
  for (int round = 0; round < rounds; ++round) {
    wrinkle.resize(0);
    for (int f = 0; f < frames; ++f) {
      const Eigen::MatrixXf x = x0 + float(sc.weight[size_t(f)]) * (x1 - x0);
      (void)rt.frame(sc.shapes[size_t(f)], loaded_vae.decode(loaded_wen.predict(x)), kPaperTemporalLambda, wrinkle);
      if (round > 0) continue;
      fast_wrinkles.push_back(wrinkle);
      input_error += (x - full.features[size_t(f)]).squaredNorm(), input_norm += full.features[size_t(f)].squaredNorm();
    }
  }
  const double fast_fps = rounds * frames / seconds_since(t0);
  double diff = 0, norm = 0, transfer_diff = 0;
  Eigen::VectorXd w;  // the transfer alone, on the full path's own maps: what the linearisation costs
  for (int f = 0; f < frames; ++f) {
    diff += (fast_wrinkles[size_t(f)] - full.wrinkles[size_t(f)]).squaredNorm();
    norm += full.wrinkles[size_t(f)].squaredNorm();
    (void)rt.frame(sc.shapes[size_t(f)], full.maps[size_t(f)], kPaperTemporalLambda, w);
    transfer_diff += (w - full.wrinkles[size_t(f)]).squaredNorm();
  }
  return {long(sc.target.neutral.rows()), vae.arch.size, fast_fps, full.fps, std::sqrt(diff / norm), std::sqrt(transfer_diff / norm),
          std::sqrt(input_error / input_norm), setup};
}

// A VAE trained one epoch on 12 maps of a fixed pattern: its cost per
// decode does not depend on what it learnt.
TrainedVae bench_vae(int map_size) {
  VaeTrainOptions vo;
  vo.arch.size = map_size, vo.epochs = 1, vo.batch = 6;
  MapSet maps;
  maps.size = map_size;
  maps.values.assign(size_t(12 * map_size * map_size), 0.0f);
  for (size_t i = 0; i < maps.values.size(); ++i) maps.values[i] = 0.01f * std::sin(0.37f * float(i % 977));
  return train_vae(maps, vo);
}

// One row of the per-frame table: a target of `rows` rows, each stage's
// seconds over three frames and the setup.
void per_frame_row(int rows, const FaceModel& ref, const Eigen::MatrixX3i& rF, const Eigen::MatrixX3d& ref_n, const BilinearModel& bilinear,
                   const TrainedVae& vae, const TrainedWen& wen, const FitOptions& fo, const Eigen::VectorXd& w_exp) {
  const bench::Target target = bench::make_target(rows, ref, w_exp);
  const Eigen::MatrixX3i& tF = target.F;
  const Eigen::MatrixX3d &tn = target.neutral, &te = target.expression;
  // Once per target: S~_n, the reference's factorization, the wrinkle transfer's registration and factorization.
  auto t0 = Clock::now();
  const Registration registered = register_nonrigid(rF, ref_n, tF, tn, RealTimeScene::reference_to_target(target));
  const DeformationTransfer reference_dt(rF, ref_n);
  WrinkleTransfer wt(tF, tn, rF, ref_n, target.to_reference);
  wt.keep_reference_low_frequencies(kReferenceLowFrequencyLength);  // as transfer.wrinkles does
  const double setup = seconds_since(t0);
  double eq11 = 0, fit = 0, synth = 0, build = 0, transfer = 0;
  const int reps = 3;
  TriangleTransforms previous;
  for (int r = 0; r < reps; ++r) {
    t0 = Clock::now();
    const Eigen::MatrixX3d s_tilde_e = registered_expression({tF, tn}, te, registered.positions);
    const Eigen::MatrixX3d s_e = extended_transfer(reference_dt, {rF, ref_n}, registered.positions, s_tilde_e).positions;
    eq11 += seconds_since(t0);
    t0 = Clock::now();
    const FitResult f = fit_bilinear(bilinear, s_e, fo);
    fit += seconds_since(t0);
    t0 = Clock::now();
    const std::vector<float> map = vae_decode(vae, wen_predict(wen, RealTimeScene::features(f)));
    synth += seconds_since(t0);
    t0 = Clock::now();
    const Eigen::MatrixX3d hat_e = bilinear.face(f.w_id, f.w_exp);
    const Eigen::MatrixX3d hat_ew = displace_along_normals(ref.neutral, hat_e, sample_map(ref.neutral, map, vae.arch.size, vae.arch.size));
    build += seconds_since(t0);
    t0 = Clock::now();
    (void)wt.frame(te, hat_e, hat_ew, previous, 0.2, &previous);
    transfer += seconds_since(t0);
  }
  const double total = (eq11 + fit + synth + build + transfer) / reps;
  fmt::print("{:>8} | {:>9.4f} {:>8.4f} {:>11.4f} {:>9.4f} {:>10.4f} | {:>9.4f} | {:>8.2f}\n", tn.rows(), eq11 / reps, fit / reps,
             synth / reps, build / reps, transfer / reps, total, setup);
}

}  // namespace

int main() {
  const FaceModel ref = make_procedural_face();
  const Eigen::MatrixX3i rF = triangles_of(ref.neutral);
  const Eigen::MatrixX3d ref_n = identity_face(ref, Eigen::VectorXd::Zero(ref.n_identity_modes()));
  const BilinearModel bilinear = reference_bilinear(ref);
  const int map_size = 64;
  const TrainedVae vae = bench_vae(map_size);
  WenTrainOptions wo;
  wo.epochs = 1;
  Eigen::MatrixXf features = Eigen::MatrixXf::Random(24, bilinear.k_id() + bilinear.k_exp());
  const TrainedWen wen = train_wen(features, Eigen::MatrixXf::Random(24, 128), wo);

  FitOptions fo;
  fo.markers = ref.landmarks;
  fo.marker_noise = 0.05;
  const Eigen::VectorXd w_exp = expression_weights(ref, {"browInnerUp_L=0.8", "browInnerUp_R=0.8", "mouthSmile_L=0.6", "mouthSmile_R=0.6"});
  fmt::print("pipeline per frame (reference: procedural face, {} vertices; {}² maps; setup excluded)\n", ref_n.rows(), map_size);
  fmt::print("{:>8} | {:>9} {:>8} {:>11} {:>9} {:>10} | {:>9} | {:>8}\n", "vertices", "Eq. 11 s", "fit s", "WEN+dec s", "S^_e+w s",
             "transfer s", "frame s", "setup s");
  for (int rows : bench::kTargetRows) per_frame_row(rows, ref, rF, ref_n, bilinear, vae, wen, fo, w_exp);
  fmt::print("frame: Eq. 11 (S~_n carried onto T_e, one solve on the reference) + fit + WEN and decoder + S^_e, S^_{{e+w}}\n"
             "+ the Eq. 15 transfer; setup (once per target): both registrations and factorizations.\n");
  const RealTime small = real_time_path(ref, rF, ref_n, bilinear, vae, wen, fo, w_exp);
  // The demo's maps are 128² (graphs/demo.yaml map_size): the decoder's cost grows with them.
  const RealTime demo = real_time_path(ref, rF, ref_n, bilinear, bench_vae(128), wen, fo, w_exp);
  fmt::print("real-time path: {} vertices, {:.1f} fps (full path {:.1f} fps) with the demo's {}² maps, {:.1f} fps (full path {:.1f} fps) "
             "with {}²; one core; wrinkles {:.1f}% and {:.1f}% RMS from the full path's ({:.1f}% and {:.1f}% on the full path's own maps: "
             "the transfer's linearisation; WEN inputs {:.2f}% from the per-frame fits); setup {:.2f} s\n",
             demo.vertices, demo.fps, demo.full_fps, demo.map_size, small.fps, small.full_fps, small.map_size, 100 * demo.off,
             100 * small.off, 100 * demo.transfer_off, 100 * small.transfer_off, 100 * demo.input_off, demo.setup);
}
