// eval.wrinkles: Table 1 of the paper for one trained VAE + WEN pair.
#include <fmt/format.h>

#include <map>

#include "graph/api/registry.h"
#include "nodes/values/mesh.h"
#include "graph/api/types/metrics.h"
#include "nodes/values/face_frame_value.h"
#include "base/geometry/kept_depth.h"
#include "nodes/stages/tensorize/uv_map.h"
#include "nodes/stages/learning/evaluation.h"
#include "nodes/modules/learning/learning_values.h"

namespace furrow {

namespace {

constexpr size_t kChunk = 16;  // test maps in memory at once

// Map k of a chunk as a float_map with the truth's mask.
ValuePtr chunk_map(const MapSet& chunk, size_t k, const std::vector<float>& values) {
  auto m = std::make_shared<FloatMap>(chunk.size, chunk.size, 1);
  const size_t t = chunk.texels();
  std::copy(values.begin() + long(k * t), values.begin() + long((k + 1) * t), m->data.begin());
  m->mask.assign(chunk.masks.begin() + long(k * t), chunk.masks.begin() + long((k + 1) * t));
  return m;
}

}  // namespace

class EvaluateWrinklesNode final : public Node {
  static constexpr In<VaeModelValue> kVae{"vae"};
  static constexpr In<WenModelValue> kWen{"wen"};
  static constexpr In<Seq<FloatMap>> kMaps{"maps"};
  static constexpr In<Seq<FaceFrameValue>> kFrames{"frames"};
  static constexpr In<Mesh> kTopology{"topology"};
  static constexpr Out<Metrics> kVaeMetrics{"vae_metrics"};
  static constexpr Out<Metrics> kWenMetrics{"wen_metrics"};
  static constexpr Out<Metrics> kBaselineMetrics{"baseline_metrics"};
  static constexpr Out<Metrics> kVertexMetrics{"vertex_metrics"};
  static constexpr Out<Table> kTable{"table"};
  static constexpr Out<Seq<FloatMap>> kVaeMaps{"vae_maps"};
  static constexpr Out<Seq<FloatMap>> kWenMaps{"wen_maps"};
  static constexpr Out<Seq<FloatMap>> kVaeErrors{"vae_errors"};
  static constexpr Out<Seq<FloatMap>> kWenErrors{"wen_errors"};

 public:
  static NodeSpec describe() {
    return NodeSpec("eval.wrinkles", "6",
                    "Per-element error over a test split, as the paper's Table 1: the absolute per-texel difference "
                    "inside the UV mask, in the maps' displacement units, as mean ± SD and median, for the VAE "
                    "(reconstruction through the latent mean) and for the WEN (prediction from the identity and "
                    "expression vectors, then the decoder); with the error maps (Fig. 4) and the predicted maps. The median is read "
                    "off a histogram (within 0.012%); the test maps are read 16 at a time. In the vertex domain "
                    "too: each map sampled back at the topology's vertices against the frames' true displacement, as "
                    "kept depth (the least-squares slope, 1 = furrows as deep as the truth) and RMS error, for the "
                    "test maps themselves (the tensorization's round trip), the VAE and the WEN.")
        .input(kVae, "the trained VAE")
        .input(kWen, "the trained WEN")
        .input(kMaps, "test maps")
        .input(kFrames, "their fitted frames, in the same order, with the true displacement")
        .input(kTopology, "the frames' topology with UVs: where the vertex-domain measures sample the maps")
        .output(kVaeMetrics, "the VAE's mean, sd, median and max |error| (give the output a metrics_prefix)")
        .output(kWenMetrics, "the same for the WEN")
        .output(kBaselineMetrics, "the same for a map of zeros (no wrinkles): what the models must beat")
        .output(kVertexMetrics,
                "tensor_roundtrip_kept, tensor_roundtrip_vertex_rms, vae_vertex_kept, vae_vertex_rms, wen_vertex_kept, "
                "wen_vertex_rms, true_vertex_rms (cm)")
        .output(kTable, "Table 1: model, mean, SD, median")
        .output(kVaeMaps, "VAE reconstructions")
        .output(kWenMaps, "WEN predictions")
        .output(kVaeErrors, "|VAE − truth| per texel")
        .output(kWenErrors, "|WEN − truth| per texel");
  }
  void compute(ComputeContext& ctx) const override {
    auto vae = ctx.in(kVae);
    auto wen = ctx.in(kWen);
    auto maps = ctx.in(kMaps);
    auto frames = ctx.in(kFrames);
    if (maps->size() != frames->size())
      throw std::invalid_argument(fmt::format("{} test maps but {} test frames: they must pair up", maps->size(), frames->size()));
    if (maps->size() == 0) throw std::invalid_argument("the test split is empty");
    // A chunk of test maps at a time: the split need not fit in memory, and
    // the maps this node outputs go to the cache as they are made.
    const SequenceMapSource truth(maps);
    FeatureRecipe recipe;
    recipe.age = wen->takes_age;  // each test frame's own age
    const Eigen::MatrixXf predicted_latents = wen_predict(wen->wen, frame_feature_rows(*frames, recipe));
    const TriMesh& topology = ctx.in(kTopology)->mesh;
    Totals totals;
    for (size_t lo = 0; lo < truth.count(); lo += kChunk) {
      ctx.check_cancelled();
      const size_t hi = std::min(truth.count(), lo + kChunk);
      add_chunk(ctx, vae->vae, predicted_latents, read_maps(truth, lo, hi - lo), lo, *frames, topology, totals);
      ctx.progress().update(double(hi), double(truth.count()), "test maps");
    }
    output_results(ctx, totals, vae->loss);
  }

 private:
  struct Totals {
    ErrorAccumulator vae, wen, zero;            // map domain
    KeptDepthSum roundtrip, vae_kept, wen_kept;  // at the vertices
  };

  // One chunk of test maps (the first at `lo`): the VAE's reconstruction
  // and the WEN's prediction against the truth, in the map domain and at the
  // vertices; the maps and errors go to the outputs as they are made.
  static void add_chunk(ComputeContext& ctx, const TrainedVae& vae, const Eigen::MatrixXf& predicted_latents, const MapSet& chunk,
                        size_t lo, const Sequence& frames, const TriMesh& topology, Totals& totals) {
    const size_t n = chunk.count();
    const std::vector<float> recon = vae_decode(vae, vae_encode(vae, chunk));  // VAE: through the latent mean
    const std::vector<float> pred = vae_decode(vae, predicted_latents.middleRows(Eigen::Index(lo), Eigen::Index(n)));
    const size_t t = chunk.texels();
    std::vector<float> vae_err(chunk.values.size()), wen_err(chunk.values.size());
    const std::vector<float> zeros(chunk.values.size(), 0.f);
    totals.vae.add(chunk.values.data(), recon.data(), chunk.masks.data(), chunk.values.size(), vae_err.data());
    totals.wen.add(chunk.values.data(), pred.data(), chunk.masks.data(), chunk.values.size(), wen_err.data());
    totals.zero.add(chunk.values.data(), zeros.data(), chunk.masks.data(), chunk.values.size());
    for (size_t k = 0; k < n; ++k) {
      // What each map keeps of the frame's true displacement at the
      // vertices, sampled back as every downstream stage samples them.
      const size_t i = lo + k;
      const auto f = frames.item<FaceFrameValue>(i);
      const Eigen::VectorXd& d = f->frame.displacement;
      if (size_t(d.size()) != topology.n_vertices())
        throw std::invalid_argument(fmt::format("test frame {} (subject {}, source frame {}): {} displacement values, the topology has {} vertices",
                                                i, f->frame.subject, f->frame.source_frame, d.size(), topology.n_vertices()));
      auto one = [&](const std::vector<float>& v) { return std::vector<float>(v.begin() + long(k * t), v.begin() + long((k + 1) * t)); };
      totals.roundtrip.add(sample_map(topology, one(chunk.values), chunk.size, chunk.size), d);
      totals.vae_kept.add(sample_map(topology, one(recon), chunk.size, chunk.size), d);
      totals.wen_kept.add(sample_map(topology, one(pred), chunk.size, chunk.size), d);
      ctx.append_frame(kVaeMaps, chunk_map(chunk, k, recon));
      ctx.append_frame(kWenMaps, chunk_map(chunk, k, pred));
      ctx.append_frame(kVaeErrors, chunk_map(chunk, k, vae_err));
      ctx.append_frame(kWenErrors, chunk_map(chunk, k, wen_err));
    }
  }

  // vertex_metrics, the three map-domain metrics and Table 1.
  static void output_results(ComputeContext& ctx, const Totals& totals, const std::string& loss) {
    const ErrorStats sv = totals.vae.result(), sw = totals.wen.result(), s0 = totals.zero.result();
    const KeptDepth kr = totals.roundtrip.result(), kv = totals.vae_kept.result(), kw = totals.wen_kept.result();
    auto vm = std::make_shared<Metrics>();
    vm->set("tensor_roundtrip_kept", kr.kept);
    vm->set("tensor_roundtrip_vertex_rms", kr.rms);
    vm->set("vae_vertex_kept", kv.kept);
    vm->set("vae_vertex_rms", kv.rms);
    vm->set("wen_vertex_kept", kw.kept);
    vm->set("wen_vertex_rms", kw.rms);
    vm->set("true_vertex_rms", kr.truth_rms);
    ctx.log().info(fmt::format("at the vertices: the maps keep {:.3f} of the true depth, the VAE {:.3f}, the WEN {:.3f} "
                               "(RMS error {:.3g} / {:.3g} / {:.3g} of {:.3g})",
                               kr.kept, kv.kept, kw.kept, kr.rms, kv.rms, kw.rms, kr.truth_rms));
    ctx.out(kVertexMetrics, std::move(vm));

    auto table = std::make_shared<Table>();
    table->columns = {"model", "loss", "mean", "sd", "median", "mean_sd_x1e-3", "texels", "vertex_kept", "vertex_rms"};
    const KeptDepth k0{0, kr.truth_rms, kr.truth_rms};  // a zero map keeps nothing; its error is the truth
    const std::map<std::string, KeptDepth> vertex = {{"vae", kv}, {"wen", kw}, {"baseline", k0}};
    for (const auto& [name, s] : {std::pair<std::string, ErrorStats>{"vae", sv}, {"wen", sw}, {"baseline", s0}}) {
      auto m = std::make_shared<Metrics>();
      m->set("mean", s.mean);
      m->set("sd", s.sd);
      m->set("median", s.median);
      m->set("max", s.max);
      ctx.out(name + "_metrics", std::move(m));
      table->rows.push_back({name == "vae" ? "VAE" : name == "wen" ? "WEN" : "zero map", name == "baseline" ? "" : loss, s.mean, s.sd,
                             s.median, fmt::format("{:.2f} ± {:.2f}", s.mean * 1e3, s.sd * 1e3), double(s.texels),
                             vertex.at(name).kept, vertex.at(name).rms});
      ctx.log().info(fmt::format("{}: |error| mean {:.3g} ± {:.3g}, median {:.3g} over {} texels", name, s.mean, s.sd, s.median, s.texels));
    }
    table->rows.push_back({"maps (round trip)", "", "", "", "", "", "", kr.kept, kr.rms});
    ctx.out(kTable, std::move(table));
  }
};
FURROW_NODE(EvaluateWrinklesNode);

}  // namespace furrow
