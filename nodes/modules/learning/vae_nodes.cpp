// vae.train, vae.encode, vae.decode: the wrinkle VAE as nodes.
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/metrics.h"
#include "nodes/modules/learning/learning_values.h"
#include "nodes/modules/learning/training_progress.h"

namespace furrow {

namespace {
// vae.train's knobs, bound to the training options and their architecture
// (in the spec's order of old: it is part of the cache key).
const ParamBinding<VaeTrainOptions>& vae_training_params() {
  using O = VaeTrainOptions;
  using A = VaeArchitecture;
  static const auto binding =
      ParamBinding<O>()
          .choice("loss", &O::loss, {"edge", "l1"}, "edge-aware L1 (Eq. 8) or plain L1 (Eq. 7)")
          .add("epochs", &O::epochs, "training epochs (the paper: 50)", 1, 100000)
          .add("batch", &O::batch, "batch size (the paper: 6)", 2, 4096)
          .add("learning_rate", &O::learning_rate, "Adam learning rate (the paper: 1e-4)", 1e-9, 1)
          .add("alpha", &O::alpha, "edge weight's alpha (Eq. 8)", 0, 1e9)
          .add("w_recon", &O::w_recon, "weight of the reconstruction term (Eq. 9)", 0, 1e9)
          .add("kl_weight", &O::kl_weight, "weight of the KL term (the paper: 1)", 0, 1e9)
          .add("kl_warmup", &O::kl_warmup, "epochs over which the KL weight ramps up from 0 (0: from the start)", 0, 1e6)
          .add("latent", &O::arch, &A::latent, "latent dimension (the paper: 128)", 1, 4096)
          .add("base_channels", &O::arch, &A::base_channels, "channels of the first convolution", 1, 1024)
          .add("max_channels", &O::arch, &A::max_channels, "most channels of any convolution", 1, 4096)
          .add("dropout", &O::arch, &A::dropout, "dropout probability (the paper keeps 0.8)", 0, 0.95)
          .choice("decoder", &O::arch, &A::decoder, {"transpose", "resize"}, "decoder upsampling")
          .add("linear_path", &O::arch, &A::linear_path,
               "a linear path beside the convolutions, started at the training maps' principal components "
               "(the latent mean is the map's projection on them, one scale for every direction; the encoder's "
               "convolutions give the log-variance; output = the decoder's convolutions + a linear map of the "
               "latent, no tanh); the decoder's convolutions start silent and learn what the linear code misses. Not in "
               "the paper: on a CPU budget the paper's network alone learns the furrows too slowly")
          .add("linear_path_learning_rate", &O::linear_path_learning_rate_scale,
               "the linear path's learning rate, relative to learning_rate", 0, 1e6)
          .choice("map_encoding", &O::map_encoding, {"asinh", "linear"},
                  "how maps enter tanh's range: asinh companding (linear below the knee, logarithmic above) or linear")
          .add("map_range", &O::map_range, "displacement that maps to ±1 (0: the training maps' largest |value|)", 0, 1e9)
          .add("map_knee", &O::map_knee, "asinh's knee, in displacement units (0: the training maps' RMS)", 0, 1e9)
          .add("seed", &O::seed, "initialisation, shuffling and dropout seed", 0, 1e15)
          .add("threads", &O::threads, kTrainingThreadsDoc, 0, 1024);
  return binding;
}
}  // namespace

class TrainVaeNode final : public Node {
  static constexpr In<Seq<FloatMap>> kMaps{"maps"};
  static constexpr Out<VaeModelValue> kModel{"model"};
  static constexpr Out<Metrics> kMetrics{"metrics"};
  static constexpr Out<Table> kHistory{"history"};

 public:
  static NodeSpec describe() {
    NodeSpec spec = NodeSpec("vae.train", "6",
                             "Trains the wrinkle VAE (paper section 5.1, Fig. 3; Eq. 4-9) on wrinkle maps. Encoder: strided "
                             "Conv2d(k5, s2, padding 2) layers from the map size down to 4×4, channels doubling from "
                             "base_channels to max_channels, each with batch norm, LeakyReLU(0.2) and dropout; linear layers to "
                             "the latent mean and log-variance; z = mu + sigma·eps (Eq. 6). Decoder: linear to 4×4, then "
                             "ConvTranspose2d(k5, s2, padding 2, output padding 1) layers (or nearest ×2 + Conv2d with "
                             "decoder: resize; transpose measured faster on CPU with OpenBLAS), tanh last. Maps enter encoded "
                             "into tanh's range (map_encoding; default asinh companding, linear below the knee = the training "
                             "maps' RMS, logarithmic above, their largest |value| at ±1: wrinkle maps are sparse, and a linear "
                             "scale either hides the fine detail or saturates the furrows); texels outside the UV mask are zero in and "
                             "never count in the loss. Loss: w_recon · "
                             "(edge-aware or plain L1, a mean over valid texels) + KL (summed over latent dimensions); the "
                             "edge weight log(alpha·G + 1) takes G on the truth divided by the map range (largest |value| at 1, "
                             "linear whatever the encoding: companding would flatten the furrows' edges). Adam; a checkpoint each "
                             "epoch in the node's work folder, from which an interrupted run resumes.")
                        .input(kMaps, "training wrinkle maps (square, one channel)")
                        .output(kModel, "the trained VAE")
                        .output(kMetrics,
                                "vae_train_loss, vae_train_recon, vae_train_kl, vae_maps_per_second, vae_epochs; with ranks also "
                                "vae_allreduce_share and per rank R vae_rankR_epoch_seconds, vae_rankR_allreduce_share")
                        .output(kHistory, "per epoch: epoch, loss, recon, kl (training curves)");
    vae_training_params().declare(spec);
    return spec.ranks_param("ranks", kTrainingRanksDoc, 256);
  }
  // The map size the maps' producer will give, checked now: found when
  // training starts, it failed after every map had been computed.
  void infer(const Params&, const FactsByPort& in, FactsByPort&) const override {
    const StaticFacts* maps = facts_of(in, kMaps);
    if (!maps || !maps->map_size) return;
    VaeArchitecture a;
    a.size = *maps->map_size;
    check_architecture(a);
  }
  void compute(ComputeContext& ctx) const override {
    const auto& p = ctx.params();
    // The maps stay in the cache; training reads them a batch at a time.
    const SequenceMapSource train(ctx.in(kMaps));
    VaeTrainOptions o = vae_training_params().read(p);
    o.arch.size = train.size();
    o.threads = training_threads(ctx, o.threads);
    o.parallel = data_parallel_of(ctx);
    warn_if_cores_are_busy(ctx, o.threads, o.parallel);
    ctx.log().info(fmt::format("{} maps of {}×{}, {} loss, {} epochs, batch {}", train.count(), train.size(), train.size(), o.loss,
                               o.epochs, o.batch));
    TrainingProgress progress(ctx, "VAE", o.epochs);
    auto v = std::make_shared<VaeModelValue>();
    v->vae = progress.with_resume_advice(o.parallel, [&] { return train_vae(train, o, progress.hooks()); });
    v->loss = o.loss;
    const EpochStats& last = v->vae.history.back();
    auto m = std::make_shared<Metrics>();
    m->set("vae_train_loss", last.loss);
    m->set("vae_train_recon", last.recon);
    m->set("vae_train_kl", last.kl);
    m->set("vae_maps_per_second", progress.mean_throughput(v->vae.history));
    m->set("vae_epochs", double(v->vae.history.size()));
    TrainingProgress::set_rank_metrics(*m, "vae", v->vae.history);
    ctx.log().info(v->summary());
    ctx.out(kHistory, TrainingProgress::history_table(v->vae.history, true));
    ctx.out(kModel, std::move(v));
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(TrainVaeNode);

class EncodeMapsNode final : public Node {
  static constexpr In<VaeModelValue> kModel{"model"};
  static constexpr In<Seq<FloatMap>> kMaps{"maps"};
  static constexpr Out<Matrix> kLatents{"latents"};

 public:
  static NodeSpec describe() {
    return NodeSpec("vae.encode", "1", "Latent means of wrinkle maps through the VAE's encoder (inference mode): one row per map.")
        .input(kModel, "the trained VAE")
        .input(kMaps, "the maps")
        .output(kLatents, "N × latent means");
  }
  void compute(ComputeContext& ctx) const override {
    auto vae = ctx.in(kModel);
    const Eigen::MatrixXf z = vae_encode(vae->vae, SequenceMapSource(ctx.in(kMaps)));
    ctx.out(kLatents, std::make_shared<Matrix>(z.cast<double>()));
  }
};
FURROW_NODE(EncodeMapsNode);

class DecodeLatentsNode final : public Node {
  static constexpr In<VaeModelValue> kModel{"model"};
  static constexpr In<Matrix> kLatents{"latents"};
  static constexpr OptionalIn<FloatMap> kTemplate{"template"};
  static constexpr Out<Seq<FloatMap>> kMaps{"maps"};

 public:
  static NodeSpec describe() {
    return NodeSpec("vae.decode", "2",
                    "Wrinkle maps (displacement units) decoded from latent vectors, one per row; the mask of the "
                    "optional template map is put on each.")
        .input(kModel, "the trained VAE")
        .input(kLatents, "N × latent vectors")
        .input(kTemplate, "a map whose mask the outputs take")
        .output(kMaps, "the decoded maps");
  }
  void compute(ComputeContext& ctx) const override {
    auto vae = ctx.in(kModel);
    const Eigen::MatrixXf z = ctx.in(kLatents)->value.cast<float>();
    MapSet out;
    out.size = vae->vae.arch.size;
    out.values = vae_decode(vae->vae, z);
    if (auto t = ctx.in(kTemplate)) {
      if (t->height != out.size || t->width != out.size)
        throw std::runtime_error(fmt::format("template map is {}×{}, the VAE's maps {}×{}", t->height, t->width, out.size, out.size));
      for (size_t i = 0; i < out.count(); ++i) out.masks.insert(out.masks.end(), t->mask.begin(), t->mask.end());
      if (t->mask.empty()) out.masks.clear();
    }
    std::vector<ValuePtr> items;
    for (size_t i = 0; i < out.count(); ++i) items.push_back(float_map_from(out, i));
    ctx.out(kMaps, std::make_shared<Sequence>("float_map", std::move(items)));
  }
};
FURROW_NODE(DecodeLatentsNode);

}  // namespace furrow
