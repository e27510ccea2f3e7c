// mesh.distance: how far one mesh is from another of the same topology
// (a result against its ground truth), for ablation metrics.
#include <fmt/format.h>

#include <cmath>

#include "graph/api/registry.h"
#include "nodes/values/mesh.h"
#include "graph/api/types/metrics.h"
#include "base/geometry/mesh_arrays.h"

namespace furrow {

class MeshDistanceNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr In<Mesh> kTruth{"truth"};
  static constexpr OptionalIn<Mesh> kRest{"rest"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return NodeSpec("mesh.distance", "1",
                    "Per-vertex distance between two meshes of one topology (a result and its truth): RMS and "
                    "maximum; given the rest shape the truth moved from, also the RMS relative to the truth's own "
                    "RMS displacement from it.")
        .input(kMesh, "the result")
        .input(kTruth, "the expected mesh (same vertex count)")
        .input(kRest, "the truth's rest shape, for the relative error")
        .output(kMetrics, "rms, max, and relative (with rest)");
  }
  void compute(ComputeContext& ctx) const override {
    const Eigen::MatrixX3d a = positions_of(ctx.in(kMesh)->mesh), b = positions_of(ctx.in(kTruth)->mesh);
    if (a.rows() != b.rows())
      throw std::runtime_error(fmt::format("input 'mesh' has {} vertices, 'truth' {}", a.rows(), b.rows()));
    if (a.rows() == 0) throw std::runtime_error("input 'mesh' is empty");
    const Eigen::VectorXd d = (a - b).rowwise().norm();
    auto m = std::make_shared<Metrics>();
    const double rms = std::sqrt(d.squaredNorm() / double(d.size()));
    m->set("rms", rms);
    m->set("max", d.maxCoeff());
    if (ctx.has(kRest)) {
      const Eigen::MatrixX3d r = positions_of(ctx.in(kRest)->mesh);
      if (r.rows() != b.rows()) throw std::runtime_error(fmt::format("input 'rest' has {} vertices, 'truth' {}", r.rows(), b.rows()));
      const double moved = std::sqrt((b - r).rowwise().squaredNorm().mean());
      m->set("relative", moved > 0 ? rms / moved : 0.0);
    }
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(MeshDistanceNode);

}  // namespace furrow
