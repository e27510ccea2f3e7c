// mesh.region_wrinkles: transferred wrinkles against the target's own true
// ones, per face region and per frame (the paper's Fig. 17 as numbers), and
// how much the result puts where the truth has no wrinkles
// (nodes/stages/face_model/region_comparison.h).
#include <algorithm>
#include <fmt/format.h>
#include <memory>

#include "base/geometry/mesh_arrays.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/stages/face_model/region_comparison.h"
#include "nodes/values/face_model_value.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {

namespace {

// Each region's sums over the frames where it holds wrinkles: the kept
// depth's and the RMS error's, and all regions' kept together.
struct RegionTotals {
  explicit RegionTotals(size_t regions) : et(regions, 0), tt(regions, 0), err(regions, 0), weight(regions, 0) {}
  // Frame f's regions: a table row each, and the wrinkled ones' sums.
  void add(size_t f, const RegionComparison& c, Table& table) {
    for (size_t k = 0; k < et.size(); ++k) {
      const Eigen::Index i = Eigen::Index(k);
      table.rows.push_back({double(f), c.regions[k], c.kept[i], c.rms[i], c.truth_rms[i], c.result_rms[i], c.wrinkled[k] ? 1.0 : 0.0});
      if (!c.wrinkled[k]) continue;
      et[k] += c.sum_et[i], tt[k] += c.sum_tt[i], all_et += c.sum_et[i], all_tt += c.sum_tt[i];
      err[k] += c.sum_error_sq[i], weight[k] += c.sum_weight[i];
    }
  }
  void report(const std::vector<std::string>& names, Metrics& m) const {
    for (size_t k = 0; k < et.size(); ++k)
      if (tt[k] > 0) {
        m.set("kept_" + names[k], et[k] / tt[k]);
        m.set("rms_" + names[k], std::sqrt(err[k] / weight[k]));
      }
    m.set("kept_wrinkled", all_tt > 0 ? all_et / all_tt : 0.0);
  }
  std::vector<double> et, tt, err, weight;
  double all_et = 0, all_tt = 0;
};

// One frame's result, truth and (inside_from a property) the field that
// decides inside and outside, at the truth's vertices.
struct FrameFields {
  Eigen::VectorXd result, truth, mask;
};

// Inside and outside vertex by vertex: where the field's local RMS (over
// mask_length, on the truths' surface) is at least mask_fraction of its
// largest; and the parts broader than offset_length.
class VertexMask {
 public:
  VertexMask(const Mesh& truth, double mask_length, double offset_length, double fraction)
      : local_(triangles_of(truth.mesh), positions_of(truth.mesh), mask_length),
        broad_(triangles_of(truth.mesh), positions_of(truth.mesh), offset_length), fraction_(fraction) {}

  // Frame f's outside ratios (the result's and the truth's), with the
  // field's own and the broad parts' as metrics.
  std::pair<double, double> measure(size_t f, const FrameFields& x, Metrics& m) const {
    if (size_t(x.truth.size()) != size_t(local_.size()))
      throw std::runtime_error(fmt::format("frame {}: the truth has {} vertices, its first frame {}", f, x.truth.size(), local_.size()));
    const std::vector<bool> inside = wrinkled_vertices(local_, x.mask, fraction_);
    m.set(fmt::format("inside_from_outside_ratio_{:03d}", f), outside_over_inside(x.mask, inside));
    m.set(fmt::format("outside_offset_ratio_{:03d}", f), offset_ratio(x.result, inside));
    m.set(fmt::format("inside_from_outside_offset_ratio_{:03d}", f), offset_ratio(x.mask, inside));
    return {outside_over_inside(x.result, inside), outside_over_inside(x.truth, inside)};
  }

 private:
  // The RMS outside of a field's broad part over the field's RMS inside:
  // the field inside, its broad part outside, through outside_over_inside.
  double offset_ratio(const Eigen::VectorXd& field, const std::vector<bool>& inside) const {
    Eigen::VectorXd mixed = broad_.apply(field);
    for (Eigen::Index v = 0; v < field.size(); ++v)
      if (inside[size_t(v)]) mixed[v] = field[v];
    return outside_over_inside(mixed, inside);
  }
  SurfaceLowPass local_, broad_;
  double fraction_;
};

}  // namespace

namespace {

struct MeshRegionWrinklesOptions {
  std::string property = "wrinkle";
  std::string truth_property = "displacement";
  bool subtract_first = false;
  double wrinkled_fraction = 0.25;
  std::string inside_from = "truth";
  double mask_length = 0.5;
  double mask_fraction = 0.1;
  double offset_length = 1.0;
};

const ParamBinding<MeshRegionWrinklesOptions>& mesh_region_wrinkles_params() {
  static const auto b = ParamBinding<MeshRegionWrinklesOptions>()
                            .add("property", &MeshRegionWrinklesOptions::property, "the results' per-vertex scalar")
                            .add("truth_property", &MeshRegionWrinklesOptions::truth_property, "the truths' per-vertex scalar")
                            .add("subtract_first", &MeshRegionWrinklesOptions::subtract_first,
                                 "compare each later frame's change from the first (give a neutral first)")
                            .add("wrinkled_fraction", &MeshRegionWrinklesOptions::wrinkled_fraction,
                                 "a region holds wrinkles where the truth's RMS there is this part of the largest region's", 0, 1)
                            .add("inside_from", &MeshRegionWrinklesOptions::inside_from,
                                 "what decides inside and outside for outside_ratio: truth (the regions that hold the truth's "
                                 "wrinkles) or a per-vertex scalar of the results (its wrinkled vertices)")
                            .add("mask_length", &MeshRegionWrinklesOptions::mask_length,
                                 "inside_from a property: the length its local RMS is taken over (the truths' units)", 1e-9, 1e9)
                            .add("mask_fraction", &MeshRegionWrinklesOptions::mask_fraction,
                                 "inside_from a property: a vertex is inside where that local RMS is this part of the largest", 0, 1)
                            .add("offset_length", &MeshRegionWrinklesOptions::offset_length,
                                 "inside_from a property: what counts as broad for outside_offset_ratio (the truths' units)", 1e-9, 1e9);
  return b;
}

}  // namespace

class MeshRegionWrinklesNode final : public Node {
  static constexpr In<Seq<Mesh>> kMeshes{"meshes"};
  static constexpr In<Seq<Mesh>> kTruths{"truths"};
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr OptionalIn<Mesh> kNeutral{"neutral"};
  static constexpr Out<Table> kTable{"table"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return mesh_region_wrinkles_params().declare(
        NodeSpec("mesh.region_wrinkles", "4",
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
            .input(kMeshes, "the results, each with the property (e.g. transfer.wrinkles' frames)")
            .input(kTruths, "the true wrinkles, frame by frame (e.g. face.wrinkles' coarse)")
            .input(kModel, "the truths' face model (its 68 landmarks place the regions)")
            .input(kNeutral, "the truths' neutral shape, where the regions are placed (default: the model's neutral)")
            .output(kTable, "frame, region, kept, rms, truth_rms, result_rms, wrinkled (1: the truth's wrinkles are there)")
            .output(kMetrics,
                    "kept_REGION and rms_REGION over every frame (wrinkled regions only), outside_ratio_NNN and "
                    "truth_outside_ratio_NNN (the truth's own, to read it against) per frame, outside_ratio_max, "
                    "kept_wrinkled (over the wrinkled regions of every frame); with inside_from a property, "
                    "inside_from_outside_ratio_NNN (that field's own: the reference's, what the transfer is to be read against), "
                    "outside_offset_ratio_NNN and inside_from_outside_offset_ratio_NNN (the same of their parts broader than "
                    "offset_length: an offset, not the fine texture)"));
  }
  void compute(ComputeContext& ctx) const override {
    const MeshRegionWrinklesOptions o = mesh_region_wrinkles_params().read(ctx.params());
    const auto results = ctx.in(kMeshes), truths = ctx.in(kTruths);
    if (results->size() == 0) throw std::runtime_error("input 'meshes' is empty");
    if (results->size() != truths->size())
      throw std::runtime_error(fmt::format("input 'meshes' has {} frames, 'truths' {}", results->size(), truths->size()));
    const FaceRegions regions = regions_of(ctx);
    auto table = std::make_shared<Table>();
    table->columns = {"frame", "region", "kept", "rms", "truth_rms", "result_rms", "wrinkled"};
    auto m = std::make_shared<Metrics>();
    RegionTotals totals(regions.names.size());
    double worst_ratio = 0;
    const bool relative = o.subtract_first;
    if (relative && results->size() < 2) throw std::runtime_error("subtract_first: one frame only, nothing after the first to compare");
    const std::string inside_from = o.inside_from;
    const bool by_vertex = inside_from != "truth";
    const auto read = [&](size_t f) {
      return read_frame(*results, *truths, f, o.property, o.truth_property, by_vertex ? inside_from : "");
    };
    std::unique_ptr<VertexMask> mask;
    if (by_vertex)  // the truths' first frame, held: a frame may be read from the cache for this call alone
      mask = std::make_unique<VertexMask>(*truths->item<Mesh>(0), o.mask_length, o.offset_length, o.mask_fraction);
    const FrameFields first = relative ? read(0) : FrameFields{};
    for (size_t f = relative ? 1 : 0; f < results->size(); ++f) {
      FrameFields x = read(f);
      if (relative) {
        if (first.truth.size() != x.truth.size()) throw std::runtime_error(fmt::format("frame {}: another vertex count than the first's", f));
        x.result -= first.result, x.truth -= first.truth;
        if (by_vertex) x.mask -= first.mask;
      }
      if (x.truth.size() != regions.weights.rows())
        throw std::runtime_error(
            fmt::format("frame {}: the truth has {} vertices, the regions' face {}", f, x.truth.size(), regions.weights.rows()));
      const RegionComparison c = compare_by_region(x.result, x.truth, regions, o.wrinkled_fraction);
      totals.add(f, c, *table);
      const auto [ratio, truth_ratio] = by_vertex ? mask->measure(f, x, *m) : std::pair{c.outside_ratio, c.truth_outside_ratio};
      m->set(fmt::format("outside_ratio_{:03d}", f), ratio);
      m->set(fmt::format("truth_outside_ratio_{:03d}", f), truth_ratio);
      worst_ratio = std::max(worst_ratio, ratio);
    }
    totals.report(regions.names, *m);
    m->set("outside_ratio_max", worst_ratio);
    ctx.out(kTable, std::move(table));
    ctx.out(kMetrics, std::move(m));
  }

 private:
  static FaceRegions regions_of(ComputeContext& ctx) {
    const FaceModel& fm = ctx.in(kModel)->model;
    try {
      return face_regions(positions_of(ctx.has(kNeutral) ? ctx.in(kNeutral)->mesh : fm.neutral), fm.landmarks);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("input 'model': {}", e.what()));
    }
  }

  // A subdivided result's input vertices come first: it is cut to the truth's.
  static FrameFields read_frame(const Sequence& results, const Sequence& truths, size_t f, const std::string& prop,
                                const std::string& truth_prop, const std::string& inside_from) {
    FrameFields x;
    x.truth = frame_scalar_property(truths, f, truth_prop, "truths");
    x.result = frame_scalar_property(results, f, prop, "meshes");
    if (x.result.size() < x.truth.size())
      throw std::runtime_error(
          fmt::format("frame {}: 'meshes' has {} vertices, fewer than the truth's {}", f, x.result.size(), x.truth.size()));
    x.result.conservativeResize(x.truth.size());
    if (!inside_from.empty()) (x.mask = frame_scalar_property(results, f, inside_from, "meshes")).conservativeResize(x.truth.size());
    return x;
  }
};
FURROW_NODE(MeshRegionWrinklesNode);

}  // namespace furrow
