// vae.train, vae.encode, vae.decode: the wrinkle VAE as nodes.
#include <fmt/format.h>

#include "graph/registry.h"
#include "graph/types/matrix.h"
#include "graph/types/metrics.h"
#include "nodes/learning/learning_values.h"
#include "nodes/learning/training_progress.h"

namespace furrow {

class TrainVaeNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("vae.train", "6",
                    "Trains the wrinkle VAE (paper section 5.1, Fig. 3; Eq. 4-9) on wrinkle maps. Encoder: strided "
                    "Conv2d(k5, s2, padding 2) layers from the map size down to 4×4, channels doubling from "
                    "base_channels to max_channels, each with batch norm, LeakyReLU(0.2) and dropout; linear layers to "
                    "the latent mean and log-variance; z = mu + sigma·eps (Eq. 6). Decoder: linear to 4×4, then "
                    "ConvTranspose2d(k5, s2, padding 2, output padding 1) layers (or nearest ×2 + Conv2d with "
                    "decoder: resize; transpose measured faster on CPU with OpenBLAS), tanh last. Maps enter encoded "
                    "into tanh's range (map_encoding; default asinh companding, linear below the knee = the training "
                    "maps' RMS, logarithmic above, their largest |value| at ±1: wrinkle maps are sparse, and a linear "
                    "scale either hides the fine detail or saturates the furrows); texels outside the UV mask are zero in and never count in the loss. Loss: w_recon · "
                    "(edge-aware or plain L1, a mean over valid texels) + KL (summed over latent dimensions); the "
                    "edge weight log(alpha·G + 1) takes G on the truth divided by the map range (largest |value| at 1, "
                    "linear whatever the encoding: companding would flatten the furrows' edges). Adam; a checkpoint each "
                    "epoch in the node's work folder, from which an interrupted run resumes.")
        .input("maps", "seq<float_map>", "training wrinkle maps (square, one channel)")
        .output("model", "vae_model", "the trained VAE")
        .output("metrics", "metrics", "vae_train_loss, vae_train_recon, vae_train_kl, vae_maps_per_second, vae_epochs")
        .param_choice("loss", "edge", {"edge", "l1"}, "edge-aware L1 (Eq. 8) or plain L1 (Eq. 7)")
        .param_int("epochs", 50, "training epochs (the paper: 50)", 1, 100000)
        .param_int("batch", 6, "batch size (the paper: 6)", 2, 4096)
        .param_float("learning_rate", 1e-4, "Adam learning rate (the paper: 1e-4)", 1e-9, 1)
        .param_float("alpha", 1000, "edge weight's alpha (Eq. 8)", 0, 1e9)
        .param_float("w_recon", 100, "weight of the reconstruction term (Eq. 9)", 0, 1e9)
        .param_float("kl_weight", 1, "weight of the KL term (the paper: 1)", 0, 1e9)
        .param_float("kl_warmup", 0, "epochs over which the KL weight ramps up from 0 (0: from the start)", 0, 1e6)
        .param_int("latent", 128, "latent dimension (the paper: 128)", 1, 4096)
        .param_int("base_channels", 16, "channels of the first convolution", 1, 1024)
        .param_int("max_channels", 256, "most channels of any convolution", 1, 4096)
        .param_float("dropout", 0.2, "dropout probability (the paper keeps 0.8)", 0, 0.95)
        .param_choice("decoder", "transpose", {"transpose", "resize"}, "decoder upsampling")
        .param_bool("linear_path", false,
                    "a linear path beside the convolutions, started at the training maps' principal components "
                    "(the latent mean is the map's projection on them, one scale for every direction; the encoder's "
                    "convolutions give the log-variance; output = the decoder's convolutions + a linear map of the "
                    "latent, no tanh); the decoder's convolutions start silent and learn what the linear code misses. Not in "
                    "the paper: on a CPU budget the paper's network alone learns the furrows too slowly")
        .param_float("linear_path_learning_rate", 0.01, "the linear path's learning rate, relative to learning_rate", 0, 1e6)
        .param_choice("map_encoding", "asinh", {"asinh", "linear"},
                      "how maps enter tanh's range: asinh companding (linear below the knee, logarithmic above) or linear")
        .param_float("map_range", 0, "displacement that maps to ±1 (0: the training maps' largest |value|)", 0, 1e9)
        .param_float("map_knee", 0, "asinh's knee, in displacement units (0: the training maps' RMS)", 0, 1e9)
        .param_int("seed", 1, "initialisation, shuffling and dropout seed", 0, 1e15)
        .param_int("threads", 1, kTrainingThreadsDoc, 0, 1024);
  }
  void compute(ComputeContext& ctx) const override {
    const auto& p = ctx.params();
    // The maps stay in the cache; training reads them a batch at a time.
    const SequenceMapSource train(ctx.in<Sequence>("maps"));
    VaeTrainOptions o;
    o.arch.size = train.size();
    o.arch.latent = int(p.get_int("latent"));
    o.arch.base_channels = int(p.get_int("base_channels"));
    o.arch.max_channels = int(p.get_int("max_channels"));
    o.arch.dropout = p.get_float("dropout");
    o.arch.decoder = p.get_string("decoder");
    o.arch.linear_path = p.get_bool("linear_path");
    o.linear_path_learning_rate_scale = p.get_float("linear_path_learning_rate");
    o.loss = p.get_string("loss");
    o.epochs = int(p.get_int("epochs"));
    o.batch = int(p.get_int("batch"));
    o.learning_rate = p.get_float("learning_rate");
    o.alpha = p.get_float("alpha");
    o.w_recon = p.get_float("w_recon");
    o.kl_weight = p.get_float("kl_weight");
    o.kl_warmup = p.get_float("kl_warmup");
    o.map_encoding = p.get_string("map_encoding");
    o.map_range = p.get_float("map_range");
    o.map_knee = p.get_float("map_knee");
    o.seed = uint64_t(p.get_int("seed"));
    o.threads = training_threads(ctx);
    ctx.log().info(fmt::format("{} maps of {}×{}, {} loss, {} epochs, batch {}", train.count(), train.size(), train.size(), o.loss,
                               o.epochs, o.batch));
    TrainingProgress progress(ctx, "VAE", o.epochs);
    auto v = std::make_shared<VaeModelValue>();
    v->vae = train_vae(train, o, progress.hooks());
    v->loss = o.loss;
    const EpochStats& last = v->vae.history.back();
    auto m = std::make_shared<Metrics>();
    m->set("vae_train_loss", last.loss);
    m->set("vae_train_recon", last.recon);
    m->set("vae_train_kl", last.kl);
    m->set("vae_maps_per_second", progress.mean_throughput(v->vae.history));
    m->set("vae_epochs", double(v->vae.history.size()));
    ctx.log().info(v->summary());
    ctx.out("model", std::move(v));
    ctx.out("metrics", std::move(m));
  }
};
FURROW_NODE(TrainVaeNode);

class EncodeMapsNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("vae.encode", "1", "Latent means of wrinkle maps through the VAE's encoder (inference mode): one row per map.")
        .input("model", "vae_model", "the trained VAE")
        .input("maps", "seq<float_map>", "the maps")
        .output("latents", "matrix", "N × latent means");
  }
  void compute(ComputeContext& ctx) const override {
    auto vae = ctx.in<VaeModelValue>("model");
    const Eigen::MatrixXf z = vae_encode(vae->vae, SequenceMapSource(ctx.in<Sequence>("maps")));
    ctx.out("latents", std::make_shared<Matrix>(z.cast<double>()));
  }
};
FURROW_NODE(EncodeMapsNode);

class DecodeLatentsNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("vae.decode", "2",
                    "Wrinkle maps (displacement units) decoded from latent vectors, one per row; the mask of the "
                    "optional template map is put on each.")
        .input("model", "vae_model", "the trained VAE")
        .input("latents", "matrix", "N × latent vectors")
        .input("template", "float_map", "a map whose mask the outputs take", true)
        .output("maps", "seq<float_map>", "the decoded maps");
  }
  void compute(ComputeContext& ctx) const override {
    auto vae = ctx.in<VaeModelValue>("model");
    const Eigen::MatrixXf z = ctx.in<Matrix>("latents")->value.cast<float>();
    MapSet out;
    out.size = vae->vae.arch.size;
    out.values = vae_decode(vae->vae, z);
    if (auto t = ctx.in<FloatMap>("template")) {
      if (t->height != out.size || t->width != out.size)
        throw std::runtime_error(fmt::format("template map is {}×{}, the VAE's maps {}×{}", t->height, t->width, out.size, out.size));
      for (size_t i = 0; i < out.count(); ++i) out.masks.insert(out.masks.end(), t->mask.begin(), t->mask.end());
      if (t->mask.empty()) out.masks.clear();
    }
    std::vector<ValuePtr> items;
    for (size_t i = 0; i < out.count(); ++i) items.push_back(float_map_from(out, i));
    ctx.out("maps", std::make_shared<Sequence>("float_map", std::move(items)));
  }
};
FURROW_NODE(DecodeLatentsNode);

}  // namespace furrow
