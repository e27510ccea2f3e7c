// wen.train, wen.predict, wen.sample, wen.interpolate: the Wrinkle Embedding
// Network and what it does with the VAE's decoder (paper section 5, Fig. 13
// and 18).
#include <fmt/format.h>

#include <array>
#include <random>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/metrics.h"
#include "nodes/values/face_frame_value.h"
#include "nodes/modules/learning/learning_values.h"
#include "nodes/modules/learning/training_progress.h"

namespace furrow {

namespace {

void check_pair(const VaeModelValue& vae, const WenModelValue& wen) {
  if (vae.vae.arch.latent != wen.wen.arch.latent)
    throw std::runtime_error(fmt::format("the WEN predicts {} latent values, the VAE has {}", wen.wen.arch.latent, vae.vae.arch.latent));
}

// Decoded maps carrying the template's mask (when given).
std::vector<ValuePtr> decode_maps(const VaeModelValue& vae, const Eigen::MatrixXf& z, const FloatMap* templ) {
  MapSet out;
  out.size = vae.vae.arch.size;
  out.values = vae_decode(vae.vae, z);
  std::vector<ValuePtr> maps;
  for (size_t i = 0; i < out.count(); ++i) {
    auto m = float_map_from(out, i);
    if (templ && templ->height == m->height && templ->width == m->width) m->mask = templ->mask;
    maps.push_back(std::move(m));
  }
  return maps;
}

// How a trained WEN reads frames, with the age a node's `age` param asks for
// (negative: each frame's own).
FeatureRecipe recipe_of(const WenModelValue& wen, double age_param) {
  FeatureRecipe r;
  r.age = wen.takes_age;
  if (age_param >= 0) r.age_override = age_param;
  return r;
}

// The `age` param of wen.predict and wen.sample, after their own.
struct AgeOption {
  double age = -1;
};

const ParamBinding<AgeOption>& age_params() {
  static const auto b =
      ParamBinding<AgeOption>().add("age", &AgeOption::age,
                                    "the subject's age in years for the prediction (a WEN trained with ages); -1: each frame's own "
                                    "(its capture's age:), or 35 where it has none",
                                    -1, 120);
  return b;
}

struct PredictOptions {
  bool strict = false;
  bool identity_from_input = false;
};

const ParamBinding<PredictOptions>& predict_params() {
  static const auto b =
      ParamBinding<PredictOptions>()
          .add("strict", &PredictOptions::strict, "an input outside what the WEN was trained on is an error, not a warning")
          .add("identity_from_input", &PredictOptions::identity_from_input,
               "take the identity from the identity input rather than from the frame (the paper: the frame's)");
  return b;
}

struct SampleOptions {
  int count = 6;
  double sigma = 0.1;
  uint64_t seed = 1;
};

const ParamBinding<SampleOptions>& sample_params() {
  static const auto b = ParamBinding<SampleOptions>()
                            .add("count", &SampleOptions::count, "maps to draw (the first without noise)", 1, 10000)
                            .add("sigma", &SampleOptions::sigma, "noise SD on the standardised feature vector", 0, 100)
                            .add("seed", &SampleOptions::seed, "noise seed", 0, 1e15);
  return b;
}

struct InterpolateOptions {
  std::vector<double> identity_frames{0, 1};
  std::vector<double> expression_frames{0, 1};
  int grid = 5;
};

const ParamBinding<InterpolateOptions>& interpolate_params() {
  using O = InterpolateOptions;
  static const auto b =
      ParamBinding<O>()
          .add("identity_frames", &O::identity_frames, "the two frames whose identity vectors are the rows' ends (negative: from the end)")
          .add("expression_frames", &O::expression_frames, "the two frames whose expression vectors are the columns' ends")
          .add("grid", &O::grid, "N: maps per side", 2, 64);
  return b;
}

// The inputs every predicting node (wen.predict, wen.sample, wen.interpolate) takes.
constexpr In<VaeModelValue> kVae{"vae"};
constexpr In<WenModelValue> kWen{"wen"};
constexpr OptionalIn<FloatMap> kTemplate{"template"};

NodeSpec& predictor_inputs(NodeSpec& s) {
  return s.input(kVae, "the trained VAE (its decoder)")
      .input(kWen, "the trained WEN")
      .input(kTemplate, "a map whose UV mask the outputs take");
}

}  // namespace

namespace {
// wen.train's knobs, bound to the training options and their architecture
// (in the spec's order of old: it is part of the cache key).
const ParamBinding<WenTrainOptions>& wen_training_params() {
  using O = WenTrainOptions;
  using A = WenArchitecture;
  static const auto binding = ParamBinding<O>()
                                  .add("epochs", &O::epochs, "training epochs (the paper: 75)", 1, 100000)
                                  .add("batch", &O::batch, "batch size (the paper: 12)", 2, 4096)
                                  .add("learning_rate", &O::learning_rate, "Adam learning rate (the paper: 1e-3)", 1e-9, 1)
                                  .choice("schedule", &O::schedule, {"constant", "cosine"},
                                          "the learning rate over the epochs: constant (the paper) or falling to 0 by half a cosine wave")
                                  .add("ensemble", &O::ensemble,
                                       "networks trained alike from seeds seed, seed + 1, ...; the prediction is their mean "
                                       "(1: the paper's single network)",
                                       1, 1000)
                                  .add("hidden", &O::arch, &A::hidden, "units per hidden layer (the paper: 1024)", 1, 65536)
                                  .add("layers", &O::arch, &A::layers, "hidden layers (the paper: 4)", 1, 64)
                                  .add("dropout", &O::arch, &A::dropout, "dropout probability (the paper keeps 0.8)", 0, 0.95)
                                  .add("seed", &O::seed, "initialisation, shuffling and dropout seed", 0, 1e15)
                                  .add("threads", &O::threads, kTrainingThreadsDoc, 0, 1024)
                                  .add("identity_noise", &O::input_noise,
                                       "SD of Gaussian noise (standardised units) on the identity inputs of every training batch: the "
                                       "network then learns what varies smoothly with identity rather than telling the training people "
                                       "apart (0: the paper's plain regression)",
                                       0, 100);
  return binding;
}

// Whether the WEN takes the subject's age, after the training's options.
struct AgeInputOption {
  std::string age_input = "auto";
};

const ParamBinding<AgeInputOption>& age_input_params() {
  static const auto b =
      ParamBinding<AgeInputOption>().choice("age_input", &AgeInputOption::age_input, {"auto", "on", "off"},
                                            "the subject's age as an input between identity and expression: auto when every training frame "
                                            "has one (its capture's age:), on (then every frame must), off");
  return b;
}
}  // namespace

class TrainWenNode final : public Node {
  static constexpr In<VaeModelValue> kVae{"vae"};
  static constexpr In<Seq<FaceFrameValue>> kFrames{"frames"};
  static constexpr In<Seq<FloatMap>> kMaps{"maps"};
  static constexpr OptionalIn<Seq<FaceFrameValue>> kCalibration{"calibration"};
  static constexpr Out<WenModelValue> kModel{"model"};
  static constexpr Out<Metrics> kMetrics{"metrics"};
  static constexpr Out<Table> kHistory{"history"};

 public:
  static NodeSpec describe() {
    NodeSpec spec = NodeSpec("wen.train", "9",
                             "Trains the Wrinkle Embedding Network (paper section 5.1, Eq. 10): `layers` fully connected layers "
                             "of `hidden` units, each with batch norm, LeakyReLU(0.2) and dropout, then a linear layer to the "
                             "latent space, from a frame's standardised [identity, expression] vector to the VAE encoder's "
                             "latent mean of its map; loss: the L2 distance. Adam; a checkpoint each epoch.")
                        .input(kVae, "the trained VAE (its encoder gives the targets)")
                        .input(kFrames, "fitted training frames (identity and expression vectors)")
                        .input(kMaps, "their wrinkle maps, in the same order")
                        .input(kCalibration,
                               "held-out fitted frames of the same people (the test split): the novelty limits widen where needed so "
                               "that at most 1% of them warns")
                        .output(kModel, "the trained WEN")
                        .output(kMetrics,
                                "wen_train_loss, wen_samples_per_second, wen_epochs; novelty_identity_limit, novelty_expression_limit "
                                "and, with calibration frames, calibration_frames and calibration_warned_before (their share above "
                                "the training's own limits); with ranks also wen_allreduce_share and per rank R wen_rankR_epoch_seconds, "
                                "wen_rankR_allreduce_share")
                        .output(kHistory,
                                "per epoch (the ensemble's members one after another): epoch, loss "
                                "(training curves)");
    age_input_params().declare(wen_training_params().declare(spec));
    return spec.ranks_param("ranks", kTrainingRanksDoc, 256);
  }
  void compute(ComputeContext& ctx) const override {
    const auto& p = ctx.params();
    auto vae = ctx.in(kVae);
    auto frames = ctx.in(kFrames);
    auto maps = ctx.in(kMaps);
    if (frames->size() != maps->size())
      throw std::runtime_error(fmt::format("{} frames but {} maps: they must pair up", frames->size(), maps->size()));
    const std::string age_input = age_input_params().read(p).age_input;
    FeatureRecipe recipe;
    recipe.age = age_input == "on" || (age_input == "auto" && every_frame_has_an_age(*frames));
    recipe.require_age = true;
    const Eigen::MatrixXf x = frame_feature_rows(*frames, recipe);
    const Eigen::MatrixXf z = vae_encode(vae->vae, SequenceMapSource(maps));
    WenTrainOptions o = wen_training_params().read(p);
    o.threads = training_threads(ctx, o.threads);
    o.parallel = data_parallel_of(ctx);
    warn_if_cores_are_busy(ctx, o.threads, o.parallel);
    o.noisy_inputs = frames->size() ? int(frames->item<FaceFrameValue>(0)->fit_identity.size()) : 0;
    ctx.log().info(fmt::format("{} samples, {} features{} -> {} latent, {} epochs, batch {}", x.rows(), x.cols(),
                               recipe.age ? " (age among them)" : "", z.cols(), o.epochs, o.batch));
    TrainingProgress progress(ctx, "WEN", o.epochs * o.ensemble);
    auto v = std::make_shared<WenModelValue>();
    v->wen = progress.with_resume_advice(o.parallel, [&] { return train_wen(x, z, o, progress.hooks()); });
    v->takes_age = recipe.age;
    v->novelty = fit_novelty(x, o.noisy_inputs, recipe.age, v->wen.feature_mean, v->wen.feature_sd);
    auto m = std::make_shared<Metrics>();
    if (ctx.has(kCalibration)) {
      auto held = ctx.in(kCalibration);
      FeatureRecipe calibration_recipe = recipe;
      calibration_recipe.require_age = recipe.age;
      const Eigen::MatrixXf hx = frame_feature_rows(*held, calibration_recipe);
      m->set("calibration_warned_before", calibrate_novelty(v->novelty, hx));
      m->set("calibration_frames", double(hx.rows()));
    }
    m->set("novelty_identity_limit", v->novelty.identity_limit);
    m->set("novelty_expression_limit", v->novelty.expression_limit);
    m->set("wen_train_loss", v->wen.history.back().loss);
    m->set("wen_samples_per_second", TrainingProgress::mean_throughput(v->wen.history));
    m->set("wen_epochs", double(v->wen.history.size()));
    TrainingProgress::set_rank_metrics(*m, "wen", v->wen.history);
    ctx.log().info(v->summary());
    ctx.out(kHistory, TrainingProgress::history_table(v->wen.history, false));
    ctx.out(kModel, std::move(v));
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(TrainWenNode);

class PredictMapNode final : public Node {
  static constexpr In<FaceFrameValue> kFrame{"frame"};
  static constexpr OptionalIn<FaceFrameValue> kIdentity{"identity"};
  static constexpr OptionalIn<Scalar> kAge{"age"};
  static constexpr Out<FloatMap> kMap{"map"};
  static constexpr Out<Metrics> kNovelty{"novelty"};

 public:
  static NodeSpec describe() {
    NodeSpec s("wen.predict", "4",
               "A frame's wrinkle map predicted from its identity and expression vectors (and age, for a WEN trained "
               "with ages): WEN, then the VAE's decoder. Run it with foreach over frames. With identity_from_input, "
               "the identity is the identity input's instead of the frame's: e.g. a target's own shape fitted in the "
               "bilinear model, so that two targets with the same expression get wrinkles of their own. Each input is "
               "scored against what the WEN was trained on (identity, expression, age: input_novelty.h); an unusual "
               "one is a warning naming what is unusual and how far, or with strict an error.");
    predictor_inputs(s)
        .input(kFrame, "a fitted frame")
        .input(kIdentity, "a fitted frame whose identity vector the WEN takes (with identity_from_input)")
        .input(kAge, "the age for this frame (years; before the age param)")
        .output(kMap, "the predicted map")
        .output(kNovelty,
                "novelty_identity (RMS SD), novelty_expression (distance to the nearest trained expression over the "
                "limit), novelty_age (years outside the trained range), novelty_score (the largest part over its "
                "limit: above 1 is unusual), novelty_unusual (1 or 0)");
    return age_params().declare(predict_params().declare(s));
  }
  void compute(ComputeContext& ctx) const override {
    auto vae = ctx.in(kVae);
    auto wen = ctx.in(kWen);
    check_pair(*vae, *wen);
    const PredictOptions o = predict_params().read(ctx.params());
    auto frame = ctx.in(kFrame);
    if (o.identity_from_input) {
      if (!ctx.has(kIdentity)) throw std::runtime_error("identity_from_input is set, but input 'identity' is not connected");
      auto id = ctx.in(kIdentity);
      if (id->fit_identity.size() != frame->fit_identity.size())
        throw std::runtime_error(fmt::format("input 'identity' has {} identity weights, the frame {}: fit both with the same "
                                             "bilinear model", id->fit_identity.size(), frame->fit_identity.size()));
      auto swapped = std::make_shared<FaceFrameValue>(*frame);
      swapped->fit_identity = id->fit_identity;
      frame = swapped;
    }
    const double age = ctx.has(kAge) ? ctx.in(kAge)->value : age_params().read(ctx.params()).age;
    const Eigen::MatrixXf x = frame_features(*frame, ctx.frame().value_or(0), recipe_of(*wen, age)).transpose();
    const Novelty n = score_novelty(wen->novelty, x.row(0).transpose());
    if (n.unusual) {
      // The log already names the node and the frame.
      const std::string what = fmt::format("{}: outside what the WEN was trained on: {}", frame->frame.subject, n.why);
      if (o.strict) throw std::runtime_error(what + " (strict)");
      ctx.log().warn(what + "; its wrinkles may be poor (" + ctx.set_advice("strict", "true") +
                     " makes this an error; the transfer graphs: --set strict=true)");
    }
    auto novelty = std::make_shared<Metrics>();
    novelty->set("novelty_identity", n.identity);
    novelty->set("novelty_expression", n.expression);
    novelty->set("novelty_age", n.age_outside);
    novelty->set("novelty_score", n.score);
    novelty->set("novelty_unusual", n.unusual ? 1 : 0);
    ctx.out(kNovelty, std::move(novelty));
    auto maps = decode_maps(*vae, wen_predict(wen->wen, x), ctx.in(kTemplate).get());
    ctx.out(kMap, maps.front());
  }
};
FURROW_NODE(PredictMapNode);

class SampleMapsNode final : public Node {
  static constexpr In<FaceFrameValue> kFrame{"frame"};
  static constexpr Out<Seq<FloatMap>> kMaps{"maps"};

 public:
  static NodeSpec describe() {
    NodeSpec s("wen.sample", "3",
               "Several plausible wrinkle maps for one face (paper Fig. 13): the WEN's input, standardised, plus "
               "Gaussian noise of SD `sigma`, decoded; the first map is the noise-free prediction.");
    predictor_inputs(s).input(kFrame, "a fitted frame").output(kMaps, "count maps");
    return age_params().declare(sample_params().declare(s));
  }
  void compute(ComputeContext& ctx) const override {
    auto vae = ctx.in(kVae);
    auto wen = ctx.in(kWen);
    check_pair(*vae, *wen);
    const SampleOptions o = sample_params().read(ctx.params());
    const Eigen::VectorXf f =
        frame_features(*ctx.in(kFrame), ctx.frame().value_or(0), recipe_of(*wen, age_params().read(ctx.params()).age));
    const int count = o.count;
    const double sigma = o.sigma;
    std::mt19937_64 rng(o.seed);
    std::normal_distribution<float> n01(0, 1);
    Eigen::MatrixXf x(count, f.size());
    for (int i = 0; i < count; ++i) {
      x.row(i) = f.transpose();
      if (i > 0)  // noise in standardised units: each component by its training spread
        for (Eigen::Index k = 0; k < f.size(); ++k) x(i, k) += float(sigma) * wen->wen.feature_sd[k] * n01(rng);
    }
    auto maps = decode_maps(*vae, wen_predict(wen->wen, x), ctx.in(kTemplate).get());
    ctx.out(kMaps, std::make_shared<Sequence>("float_map", std::move(maps)));
  }
};
FURROW_NODE(SampleMapsNode);

class InterpolateMapsNode final : public Node {
  static constexpr In<Seq<FaceFrameValue>> kFrames{"frames"};
  static constexpr Out<Seq<FloatMap>> kMaps{"maps"};

 public:
  static NodeSpec describe() {
    NodeSpec s("wen.interpolate", "3",
               "Bilinear interpolation in latent space (paper Fig. 18): the four corners are the WEN's latents for "
               "two identities × two expressions taken from frames; an N×N grid of decoded maps, row-major, rows "
               "going from the first identity to the second, columns from the first expression to the second.");
    predictor_inputs(s)
        .input(kFrames, "fitted frames to take identities and expressions from")
        .output(kMaps, "grid × grid maps, row-major");
    return interpolate_params().declare(s);
  }
  void compute(ComputeContext& ctx) const override {
    auto vae = ctx.in(kVae);
    auto wen = ctx.in(kWen);
    check_pair(*vae, *wen);
    const InterpolateOptions o = interpolate_params().read(ctx.params());
    auto frames = ctx.in(kFrames);
    auto pick = [&](const char* param, const std::vector<double>& v) {
      if (v.size() != 2) throw std::runtime_error(fmt::format("{} needs two frame indices", param));
      std::array<size_t, 2> out{};
      const double n = double(frames->size());
      for (int k = 0; k < 2; ++k) {
        const double i = v[size_t(k)] < 0 ? n + v[size_t(k)] : v[size_t(k)];  // negative: from the end
        if (i < 0 || i >= n) throw std::runtime_error(fmt::format("{}: frame {} is outside the {} frames", param, v[size_t(k)], n));
        out[size_t(k)] = size_t(i);
      }
      return out;
    };
    const auto ids = pick("identity_frames", o.identity_frames), exps = pick("expression_frames", o.expression_frames);
    auto face = [&](size_t id_frame, size_t exp_frame) {
      // [identity of one frame, expression of the other]
      const FeatureRecipe recipe = recipe_of(*wen, -1);
      Eigen::VectorXf f = frame_features(*frames->at(id_frame), id_frame, recipe);
      const auto fe = frames->item<FaceFrameValue>(exp_frame);
      const Eigen::Index k_exp = fe->fit_expression.size();
      f.tail(k_exp) = frame_features(*fe, exp_frame, recipe).tail(k_exp);
      return f;
    };
    Eigen::MatrixXf corners(4, wen->wen.arch.inputs);
    corners.row(0) = face(ids[0], exps[0]).transpose();
    corners.row(1) = face(ids[0], exps[1]).transpose();
    corners.row(2) = face(ids[1], exps[0]).transpose();
    corners.row(3) = face(ids[1], exps[1]).transpose();
    const Eigen::MatrixXf zc = wen_predict(wen->wen, corners);
    const int n = o.grid;
    Eigen::MatrixXf z(n * n, zc.cols());
    for (int r = 0; r < n; ++r)
      for (int c = 0; c < n; ++c) {
        const float u = float(r) / float(n - 1), v = float(c) / float(n - 1);
        z.row(r * n + c) = (1 - u) * (1 - v) * zc.row(0) + (1 - u) * v * zc.row(1) + u * (1 - v) * zc.row(2) + u * v * zc.row(3);
      }
    auto maps = decode_maps(*vae, z, ctx.in(kTemplate).get());
    ctx.out(kMaps, std::make_shared<Sequence>("float_map", std::move(maps)));
  }
};
FURROW_NODE(InterpolateMapsNode);

}  // namespace furrow
