// tensor.from_frame, tensor.from_mesh, tensor.to_mesh: wrinkle maps.
#include <fmt/format.h>

#include "base/geometry/kept_depth.h"
#include "graph/api/hash.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "nodes/adapters/shared/shared_fit.h"
#include "nodes/stages/tensorize/uv_fit.h"
#include "nodes/stages/tensorize/uv_map.h"
#include "nodes/values/face_frame_value.h"
#include "nodes/values/float_map.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {
namespace {

std::shared_ptr<FloatMap> to_float_map(const UvRaster& r, const std::vector<float>& values) {
  auto m = std::make_shared<FloatMap>(r.height, r.width, 1);
  m->data = values;
  m->mask = r.mask;
  return m;
}

// The map, and how much of the vertex values sampling it back keeps.
std::shared_ptr<Metrics> encode_metrics(const TriMesh& mesh, const std::vector<float>& map, int size,
                                        const Eigen::VectorXd& values) {
  const Eigen::VectorXd back = sample_map(mesh, map, size, size);
  const KeptDepth k = kept_depth(back, values);
  auto m = std::make_shared<Metrics>();
  const double n = std::max<double>(1, double(values.size()));
  m->set("tensor_roundtrip_rms", k.rms);
  m->set("tensor_roundtrip_kept", k.kept);
  m->set("displacement_rms", std::sqrt(values.squaredNorm() / n));
  m->set("displacement_max_abs", values.size() ? values.cwiseAbs().maxCoeff() : 0.0);
  return m;
}

// The two outputs of tensor.from_frame and tensor.from_mesh, which encode() sets.
constexpr Out<FloatMap> kMap{"map"};
constexpr Out<Metrics> kMetrics{"metrics"};

// How tensor.from_frame and tensor.from_mesh encode: the map's size and
// fitted or rasterized texels.
struct EncodingOptions {
  int size = 128;
  std::string encoding = "fitted";
};

const ParamBinding<EncodingOptions>& encoding_params() {
  static const auto b = ParamBinding<EncodingOptions>()
                            .add("size", &EncodingOptions::size, "map height and width (64..1024 typical)", 8, 8192)
                            .choice("encoding", &EncodingOptions::encoding, {"fitted", "rasterized"},
                                    "fitted: the texels whose bilinear samples at the vertices best reproduce the values (least "
                                    "squares; keeps 0.999 of the procedural furrows' depth at 128² where rasterizing keeps 0.68); "
                                    "rasterized: the piecewise-linear field point-sampled at texel centres");
  return b;
}

// Encodes `values` over the mesh's UVs and sets both outputs.
void encode(ComputeContext& ctx, const TriMesh& mesh, const Eigen::VectorXd& values) {
  const EncodingOptions o = encoding_params().read(ctx.params());
  const int size = o.size;
  if (o.encoding == "fitted") {
    const auto fit = shared_fit(mesh, size);
    const std::vector<float> map = fit->encode(values);
    ctx.out(kMetrics, encode_metrics(mesh, map, size, values));
    ctx.out(kMap, to_float_map(fit->raster(), map));
    return;
  }
  const UvRaster r = rasterize_uv(mesh, size, size);
  const std::vector<float> map = values_to_map(r, values);
  ctx.out(kMetrics, encode_metrics(mesh, map, size, values));
  ctx.out(kMap, to_float_map(r, map));
}

// tensor.from_mesh's own param, before the encoding's.
struct MeshPropertyOptions {
  std::string property = "displacement";
};

const ParamBinding<MeshPropertyOptions>& mesh_property_params() {
  static const auto b = ParamBinding<MeshPropertyOptions>().add("property", &MeshPropertyOptions::property, "the scalar property");
  return b;
}

}  // namespace

class FrameToMapNode final : public Node {
  static constexpr In<FaceFrameValue> kFrame{"frame"};
  static constexpr In<Mesh> kTopology{"topology"};

 public:
  static NodeSpec describe() {
    NodeSpec s("tensor.from_frame", "2",
               "A frame's per-vertex displacement as an H×W UV wrinkle map (paper section 4) with a validity mask, "
               "and the round-trip error of sampling the map back at the vertices.");
    s.input(kFrame, "the frame (with displacement)")
        .input(kTopology, "the capture's topology with UVs")
        .output(kMap, "the wrinkle map")
        .output(kMetrics, "tensor_roundtrip_rms, tensor_roundtrip_kept (slope of the sampled-back values against the given ones), displacement_rms, displacement_max_abs");
    return encoding_params().declare(s);
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort& out) const override {
    facts_of(out, kMap).map_size = encoding_params().read(p).size;
  }
  void compute(ComputeContext& ctx) const override {
    auto f = ctx.in(kFrame);
    auto topo = ctx.in(kTopology);
    const Eigen::VectorXd& d = f->frame.displacement;
    if (size_t(d.size()) != topo->mesh.n_vertices())
      throw std::runtime_error(fmt::format("frame {}: {} displacement values, the topology has {} vertices",
                                           f->frame.source_frame, d.size(), topo->mesh.n_vertices()));
    encode(ctx, topo->mesh, d);
  }
};
FURROW_NODE(FrameToMapNode);

class MeshToMapNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};

 public:
  static NodeSpec describe() {
    NodeSpec s("tensor.from_mesh", "2", "A per-vertex scalar property of a mesh as an H×W UV map with a validity mask.");
    s.input(kMesh, "the mesh, with UVs")
        .output(kMap, "the map")
        .output(kMetrics,
                "tensor_roundtrip_rms, tensor_roundtrip_kept (slope of the sampled-back values against the given ones), displacement_rms, "
                "displacement_max_abs");
    return encoding_params().declare(mesh_property_params().declare(s));
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort& out) const override {
    facts_of(out, kMap).map_size = encoding_params().read(p).size;
  }
  void compute(ComputeContext& ctx) const override {
    auto mesh = ctx.in(kMesh);
    encode(ctx, mesh->mesh, scalar_property(*mesh, mesh_property_params().read(ctx.params()).property));
  }
};
FURROW_NODE(MeshToMapNode);

namespace {

struct MapToMeshOptions {
  std::string property = "displacement";
};

const ParamBinding<MapToMeshOptions>& map_to_mesh_params() {
  static const auto b = ParamBinding<MapToMeshOptions>().add("property", &MapToMeshOptions::property, "name of the property written");
  return b;
}

}  // namespace

class MapToMeshNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr In<FloatMap> kMap{"map"};
  static constexpr Out<Mesh> kMeshOut{"mesh"};

 public:
  static NodeSpec describe() {
    return map_to_mesh_params().declare(
        NodeSpec("tensor.to_mesh", "1",
                 "Samples a UV map at the mesh's corner UVs (bilinear, averaged over a vertex's corners) into a "
                 "per-vertex scalar property.")
            .input(kMesh, "the mesh, with UVs")
            .input(kMap, "the map (channel 0)")
            .output(kMeshOut, "the mesh with the property"));
  }
  void compute(ComputeContext& ctx) const override {
    const MapToMeshOptions o = map_to_mesh_params().read(ctx.params());
    auto mesh = ctx.in(kMesh);
    auto map = ctx.in(kMap);
    std::vector<float> ch0(size_t(map->height) * size_t(map->width));
    for (int y = 0; y < map->height; ++y)
      for (int x = 0; x < map->width; ++x) ch0[size_t(y) * size_t(map->width) + size_t(x)] = map->at(y, x);
    const Eigen::VectorXd v = sample_map(mesh->mesh, ch0, map->height, map->width);
    auto out = std::make_shared<Mesh>(*mesh);
    auto h = out->add_scalar_property(o.property);
    for (auto vh : out->mesh.vertices()) out->mesh.property(h, vh) = v[vh.idx()];
    ctx.out(kMeshOut, std::move(out));
  }
};
FURROW_NODE(MapToMeshNode);

}  // namespace furrow
