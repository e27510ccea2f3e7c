// mesh.region_wrinkles: transferred wrinkles against the target's own true
// ones, per face region and per frame (the paper's Fig. 17 as numbers), and
// how much the result puts where the truth has no wrinkles
// (nodes/face_model/region_comparison.h).
#include <fmt/format.h>

#include <algorithm>
#include <memory>

#include "base/mesh_arrays.h"
#include "graph/registry.h"
#include "graph/types/metrics.h"
#include "graph/types/sequence.h"
#include "nodes/face_model/face_model_value.h"
#include "nodes/face_model/region_comparison.h"
#include "nodes/mesh_io/mesh_properties.h"
#include "nodes/values/mesh.h"

namespace furrow {

class MeshRegionWrinklesNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("mesh.region_wrinkles", "4",
                    "Results against truths per face region (forehead, glabella, crow's feet, ...): the kept depth (the "
                    "least-squares slope through the origin) and the RMS error, each vertex weighted by its region "
                    "weight; and the results' RMS outside the regions that hold the truth's wrinkles over their RMS "
                    "inside them (outside_ratio: an offset over the whole face, or wrinkles in the wrong place, raise "
                    "it). A result with more vertices than the truth (a subdivided target, whose input vertices keep "
                    "their indices) is compared at the truth's vertices. With `subtract_first`, each later frame's change from "
                    "the first (a neutral) is compared: the expression's own wrinkles, without the static ones both carry. "
                    "With `inside_from` a property of the results (transfer.wrinkles' reference_wrinkle: where the "
                    "reference has wrinkles), inside and outside are decided vertex by vertex where that field holds "
                    "wrinkles (its local RMS over `mask_length` at least `mask_fraction` of its largest), not by region.")
        .input("meshes", "seq<mesh>", "the results, each with the property (e.g. transfer.wrinkles' frames)")
        .input("truths", "seq<mesh>", "the true wrinkles, frame by frame (e.g. face.wrinkles' coarse)")
        .input("model", "face_model", "the truths' face model (its 68 landmarks place the regions)")
        .input("neutral", "mesh", "the truths' neutral shape, where the regions are placed (default: the model's neutral)", true)
        .output("table", "table", "frame, region, kept, rms, truth_rms, result_rms, wrinkled (1: the truth's wrinkles are there)")
        .output("metrics", "metrics",
                "kept_REGION and rms_REGION over every frame (wrinkled regions only), outside_ratio_NNN and "
                "truth_outside_ratio_NNN (the truth's own, to read it against) per frame, outside_ratio_max, "
                "kept_wrinkled (over the wrinkled regions of every frame); with inside_from a property, "
                "inside_from_outside_ratio_NNN (that field's own: the reference's, what the transfer is to be read against), "
                "outside_offset_ratio_NNN and inside_from_outside_offset_ratio_NNN (the same of their parts broader than "
                "offset_length: an offset, not the fine texture)")
        .param_string("property", "wrinkle", "the results' per-vertex scalar")
        .param_string("truth_property", "displacement", "the truths' per-vertex scalar")
        .param_bool("subtract_first", false, "compare each later frame's change from the first (give a neutral first)")
        .param_float("wrinkled_fraction", 0.25, "a region holds wrinkles where the truth's RMS there is this part of the largest region's", 0, 1)
        .param_string("inside_from", "truth",
                      "what decides inside and outside for outside_ratio: truth (the regions that hold the truth's "
                      "wrinkles) or a per-vertex scalar of the results (its wrinkled vertices)")
        .param_float("mask_length", 0.5, "inside_from a property: the length its local RMS is taken over (the truths' units)", 1e-9, 1e9)
        .param_float("mask_fraction", 0.1, "inside_from a property: a vertex is inside where that local RMS is this part of the largest", 0, 1)
        .param_float("offset_length", 1.0, "inside_from a property: what counts as broad for outside_offset_ratio (the truths' units)", 1e-9, 1e9);
  }
  void compute(ComputeContext& ctx) const override {
    const auto results = ctx.in<Sequence>("meshes"), truths = ctx.in<Sequence>("truths");
    if (results->size() == 0) throw std::runtime_error("input 'meshes' is empty");
    if (results->size() != truths->size())
      throw std::runtime_error(fmt::format("input 'meshes' has {} frames, 'truths' {}", results->size(), truths->size()));
    const FaceModel& fm = ctx.in<FaceModelValue>("model")->model;
    FaceRegions regions;
    try {
      regions = face_regions(positions_of(ctx.has_input("neutral") ? ctx.in<Mesh>("neutral")->mesh : fm.neutral), fm.landmarks);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("input 'model': {}", e.what()));
    }
    const std::string prop = ctx.params().get_string("property"), truth_prop = ctx.params().get_string("truth_property");
    const double fraction = ctx.params().get_float("wrinkled_fraction");
    auto table = std::make_shared<Table>();
    table->columns = {"frame", "region", "kept", "rms", "truth_rms", "result_rms", "wrinkled"};
    auto m = std::make_shared<Metrics>();
    const size_t R = regions.names.size();
    std::vector<double> et(R, 0), tt(R, 0), err(R, 0), weight(R, 0);
    double all_et = 0, all_tt = 0, worst_ratio = 0;
    const bool relative = ctx.params().get_bool("subtract_first");
    if (relative && results->size() < 2) throw std::runtime_error("subtract_first: one frame only, nothing after the first to compare");
    const std::string inside_from = ctx.params().get_string("inside_from");
    const bool by_vertex = inside_from != "truth";
    auto frame = [&](size_t f, Eigen::VectorXd& e, Eigen::VectorXd& t, Eigen::VectorXd& mask) {
      t = frame_scalar_property(*truths, f, truth_prop, "truths");
      e = frame_scalar_property(*results, f, prop, "meshes");
      if (e.size() < t.size())
        throw std::runtime_error(fmt::format("frame {}: 'meshes' has {} vertices, fewer than the truth's {}", f, e.size(), t.size()));
      e.conservativeResize(t.size());  // a subdivided result's input vertices come first
      if (by_vertex) (mask = frame_scalar_property(*results, f, inside_from, "meshes")).conservativeResize(t.size());
    };
    // The local RMS of the inside_from field, on the truths' surface.
    std::unique_ptr<SurfaceLowPass> local, broad;
    if (by_vertex) {
      const auto first = truths->item<Mesh>(0);  // held: a frame may be read from the cache for this call alone
      const Eigen::MatrixX3i F = triangles_of(first->mesh);
      const Eigen::MatrixX3d V = positions_of(first->mesh);
      local = std::make_unique<SurfaceLowPass>(F, V, ctx.params().get_float("mask_length"));
      broad = std::make_unique<SurfaceLowPass>(F, V, ctx.params().get_float("offset_length"));
    }
    // The RMS outside of a field's broad part over the field's RMS inside:
    // the field inside, its broad part outside, through outside_over_inside.
    auto offset_ratio = [&](const Eigen::VectorXd& field, const std::vector<bool>& inside) {
      Eigen::VectorXd mixed = broad->apply(field);
      for (Eigen::Index v = 0; v < field.size(); ++v)
        if (inside[size_t(v)]) mixed[v] = field[v];
      return outside_over_inside(mixed, inside);
    };
    Eigen::VectorXd e0, t0, mask0;
    if (relative) frame(0, e0, t0, mask0);
    for (size_t f = relative ? 1 : 0; f < results->size(); ++f) {
      Eigen::VectorXd e, t, mask;
      frame(f, e, t, mask);
      if (relative) {
        if (t0.size() != t.size()) throw std::runtime_error(fmt::format("frame {}: another vertex count than the first's", f));
        e -= e0, t -= t0;
        if (by_vertex) mask -= mask0;
      }
      if (t.size() != regions.weights.rows())
        throw std::runtime_error(fmt::format("frame {}: the truth has {} vertices, the regions' face {}", f, t.size(), regions.weights.rows()));
      const RegionComparison c = compare_by_region(e, t, regions, fraction);
      for (size_t k = 0; k < R; ++k) {
        table->rows.push_back({double(f), c.regions[k], c.kept[Eigen::Index(k)], c.rms[Eigen::Index(k)], c.truth_rms[Eigen::Index(k)],
                               c.result_rms[Eigen::Index(k)], c.wrinkled[k] ? 1.0 : 0.0});
        if (!c.wrinkled[k]) continue;
        const Eigen::Index i = Eigen::Index(k);
        et[k] += c.sum_et[i], tt[k] += c.sum_tt[i], all_et += c.sum_et[i], all_tt += c.sum_tt[i];
        err[k] += c.sum_error_sq[i], weight[k] += c.sum_weight[i];
      }
      double ratio = c.outside_ratio, truth_ratio = c.truth_outside_ratio;
      if (by_vertex) {
        if (size_t(t.size()) != size_t(local->size()))
          throw std::runtime_error(fmt::format("frame {}: the truth has {} vertices, its first frame {}", f, t.size(), local->size()));
        const std::vector<bool> inside = wrinkled_vertices(*local, mask, ctx.params().get_float("mask_fraction"));
        ratio = outside_over_inside(e, inside), truth_ratio = outside_over_inside(t, inside);
        m->set(fmt::format("inside_from_outside_ratio_{:03d}", f), outside_over_inside(mask, inside));
        m->set(fmt::format("outside_offset_ratio_{:03d}", f), offset_ratio(e, inside));
        m->set(fmt::format("inside_from_outside_offset_ratio_{:03d}", f), offset_ratio(mask, inside));
      }
      m->set(fmt::format("outside_ratio_{:03d}", f), ratio);
      m->set(fmt::format("truth_outside_ratio_{:03d}", f), truth_ratio);
      worst_ratio = std::max(worst_ratio, ratio);
    }
    for (size_t k = 0; k < R; ++k)
      if (tt[k] > 0) {
        m->set("kept_" + regions.names[k], et[k] / tt[k]);
        m->set("rms_" + regions.names[k], std::sqrt(err[k] / weight[k]));
      }
    m->set("kept_wrinkled", all_tt > 0 ? all_et / all_tt : 0.0);
    m->set("outside_ratio_max", worst_ratio);
    ctx.out("table", std::move(table));
    ctx.out("metrics", std::move(m));
  }
};
FURROW_NODE(MeshRegionWrinklesNode);

}  // namespace furrow
