// eval.wrinkles: Table 1 of the paper for one trained VAE + WEN pair.
#include <fmt/format.h>

#include <map>

#include "graph/registry.h"
#include "graph/types/mesh.h"
#include "graph/types/metrics.h"
#include "nodes/capture/face_frame_value.h"
#include "nodes/tensorize/kept_depth.h"
#include "nodes/tensorize/uv_map.h"
#include "nodes/learning/evaluation.h"
#include "nodes/learning/learning_values.h"

namespace furrow {

namespace {

std::vector<ValuePtr> as_maps(const MapSet& layout, const std::vector<float>& values) {
  MapSet s = layout;
  s.values = values;
  std::vector<ValuePtr> out;
  for (size_t i = 0; i < s.count(); ++i) out.push_back(float_map_from(s, i));
  return out;
}

// What a set of maps keeps of the test frames' true displacement at the
// vertices, sampled back as every downstream stage samples them.
KeptDepth vertex_kept(const TriMesh& topology, const MapSet& layout, const std::vector<float>& values, const Sequence& frames) {
  KeptDepthSum sum;
  const size_t texels = layout.texels();
  for (size_t i = 0; i < layout.count(); ++i) {
    const auto f = value_cast<FaceFrameValue>(frames.items[i]);
    const Eigen::VectorXd& truth = f->frame.displacement;
    if (size_t(truth.size()) != topology.n_vertices())
      throw std::runtime_error(fmt::format("test frame {} (subject {}, source frame {}): {} displacement values, the topology has {} vertices",
                                           i, f->frame.subject, f->frame.source_frame, truth.size(), topology.n_vertices()));
    const std::vector<float> map(values.begin() + long(i * texels), values.begin() + long((i + 1) * texels));
    sum.add(sample_map(topology, map, layout.size, layout.size), truth);
  }
  return sum.result();
}

}  // namespace

class EvaluateWrinklesNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("eval.wrinkles", "3",
                    "Per-element error over a test split, as the paper's Table 1: the absolute per-texel difference "
                    "inside the UV mask, in the maps' displacement units, as mean ± SD and median, for the VAE "
                    "(reconstruction through the latent mean) and for the WEN (prediction from the identity and "
                    "expression vectors, then the decoder); with the error maps (Fig. 4) and the predicted maps. In the vertex domain "
                    "too: each map sampled back at the topology's vertices against the frames' true displacement, as "
                    "kept depth (the least-squares slope, 1 = furrows as deep as the truth) and RMS error, for the "
                    "test maps themselves (the tensorization's round trip), the VAE and the WEN.")
        .input("vae", "vae_model", "the trained VAE")
        .input("wen", "wen_model", "the trained WEN")
        .input("maps", "seq<float_map>", "test maps")
        .input("frames", "seq<face_frame>", "their fitted frames, in the same order, with the true displacement")
        .input("topology", "mesh", "the frames' topology with UVs: where the vertex-domain measures sample the maps")
        .output("vae_metrics", "metrics", "the VAE's mean, sd, median and max |error| (give the output a metrics_prefix)")
        .output("wen_metrics", "metrics", "the same for the WEN")
        .output("baseline_metrics", "metrics", "the same for a map of zeros (no wrinkles): what the models must beat")
        .output("vertex_metrics", "metrics",
                "tensor_roundtrip_kept, tensor_roundtrip_vertex_rms, vae_vertex_kept, vae_vertex_rms, wen_vertex_kept, "
                "wen_vertex_rms, true_vertex_rms (cm)")
        .output("table", "table", "Table 1: model, mean, SD, median")
        .output("vae_maps", "seq<float_map>", "VAE reconstructions")
        .output("wen_maps", "seq<float_map>", "WEN predictions")
        .output("vae_errors", "seq<float_map>", "|VAE − truth| per texel")
        .output("wen_errors", "seq<float_map>", "|WEN − truth| per texel");
  }
  void compute(ComputeContext& ctx) const override {
    auto vae = ctx.in<VaeModelValue>("vae");
    auto wen = ctx.in<WenModelValue>("wen");
    auto maps = ctx.in<Sequence>("maps");
    auto frames = ctx.in<Sequence>("frames");
    if (maps->size() != frames->size())
      throw std::runtime_error(fmt::format("{} test maps but {} test frames: they must pair up", maps->size(), frames->size()));
    if (maps->size() == 0) throw std::runtime_error("the test split is empty");
    const MapSet truth = map_set_from(*maps);
    // VAE: through the latent mean.
    const std::vector<float> recon = vae_decode(vae->vae, vae_encode(vae->vae, truth));
    // WEN: from the fitted weights.
    const std::vector<float> pred = vae_decode(vae->vae, wen_predict(wen->wen, frame_feature_rows(*frames)));
    std::vector<float> vae_err, wen_err;
    const ErrorStats sv = map_errors(truth, recon, &vae_err), sw = map_errors(truth, pred, &wen_err);
    const ErrorStats s0 = map_errors(truth, std::vector<float>(truth.values.size(), 0.f));
    const TriMesh& topology = ctx.in<Mesh>("topology")->mesh;
    const KeptDepth kr = vertex_kept(topology, truth, truth.values, *frames), kv = vertex_kept(topology, truth, recon, *frames),
                    kw = vertex_kept(topology, truth, pred, *frames);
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
    ctx.out("vertex_metrics", std::move(vm));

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
      table->rows.push_back({name == "vae" ? "VAE" : name == "wen" ? "WEN" : "zero map", name == "baseline" ? "" : vae->loss, s.mean, s.sd, s.median,
                             fmt::format("{:.2f} ± {:.2f}", s.mean * 1e3, s.sd * 1e3), double(s.texels),
                             vertex.at(name).kept, vertex.at(name).rms});
      ctx.log().info(fmt::format("{}: |error| mean {:.3g} ± {:.3g}, median {:.3g} over {} texels", name, s.mean, s.sd, s.median, s.texels));
    }
    table->rows.push_back({"maps (round trip)", "", "", "", "", "", "", kr.kept, kr.rms});
    ctx.out("table", std::move(table));
    ctx.out("vae_maps", std::make_shared<Sequence>("float_map", as_maps(truth, recon)));
    ctx.out("wen_maps", std::make_shared<Sequence>("float_map", as_maps(truth, pred)));
    ctx.out("vae_errors", std::make_shared<Sequence>("float_map", as_maps(truth, vae_err)));
    ctx.out("wen_errors", std::make_shared<Sequence>("float_map", as_maps(truth, wen_err)));
  }
};
FURROW_NODE(EvaluateWrinklesNode);

}  // namespace furrow
