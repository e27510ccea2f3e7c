// transfer.wrinkles: the reference's wrinkles (Ŝ_e → Ŝ_{e+w}) onto a target
// of another topology, frame by frame (paper 6.3, Eq. 14; Eq. 15 with
// lambda > 0), one registration and one factorization for the whole sequence.
#include <fmt/format.h>

#include <algorithm>

#include "graph/api/registry.h"
#include "nodes/values/mesh.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/values/face_model_value.h"
#include "nodes/adapters/shared/region_gains_param.h"
#include "base/geometry/mesh_arrays.h"
#include "nodes/adapters/shared/marker_params.h"
#include "nodes/adapters/shared/registration_metrics.h"
#include "nodes/stages/transfer/deformation_check.h"
#include "nodes/adapters/shared/plausibility_param.h"
#include "nodes/stages/transfer/wrinkle_sequence.h"

namespace furrow {

namespace {

struct WrinkleTransferParams {
  double lambda = kPaperTemporalLambda;
  std::vector<double> target_markers;
  std::vector<double> reference_markers;
  double registration_jitter = 0;
  uint64_t jitter_seed = 1;
  double reference_low_frequencies = kReferenceLowFrequencyLength;
};

const ParamBinding<WrinkleTransferParams>& wrinkle_transfer_params() {
  using P = WrinkleTransferParams;
  static const auto b =
      ParamBinding<P>()
          .add("lambda", &P::lambda, "Eq. 15's temporal weight (the paper's 0.2; 0: Eq. 14, for frames that are not an animation)", 0, 1e6)
          .add("target_markers", &P::target_markers, "target vertex indices (empty: the target model's landmarks)")
          .add("reference_markers", &P::reference_markers, "reference vertex indices (empty: the reference model's landmarks)")
          .add("registration_jitter", &P::registration_jitter,
               "a registration per frame, as the paper's and as trackers err: the target's points on the reference "
               "slide by a smooth random field of this RMS (reference units, cm for the bundled models), another each "
               "frame (0: one registration for every frame). What makes Eq. 14 flicker (Fig. 9)",
               0, 1e6)
          .add("jitter_seed", &P::jitter_seed, "the per-frame fields' seed (frame f: seed + f)", 0, 1e9)
          .add("reference_low_frequencies", &P::reference_low_frequencies,
               "a length (reference units, cm for the bundled models): the result's displacement broader than it "
               "is replaced by the reference's own there, so that the least squares' residual does not spread over "
               "the face as an offset (WrinkleTransfer::keep_reference_low_frequencies). 0: the paper's Eq. 14/15 alone",
               0, 1e6);
  return b;
}

}  // namespace

class WrinkleTransferNode final : public Node {
  static constexpr In<Mesh> kTargetNeutral{"target_neutral"};
  static constexpr In<Seq<Mesh>> kTargetFrames{"target_frames"};
  static constexpr In<Mesh> kReferenceNeutral{"reference_neutral"};
  static constexpr In<Seq<Mesh>> kReferenceCoarse{"reference_coarse"};
  static constexpr In<Seq<Mesh>> kReferenceWrinkled{"reference_wrinkled"};
  static constexpr OptionalIn<FaceModelValue> kTargetModel{"target_model"};
  static constexpr OptionalIn<FaceModelValue> kReferenceModel{"reference_model"};
  static constexpr Out<Seq<Mesh>> kFrames{"frames"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    NodeSpec spec("transfer.wrinkles", "14",
                    "Transfers wrinkles from the reference to a target of another topology, for every frame: the "
                    "target's neutral T'_n is registered onto the reference neutral once; per frame its points are "
                    "placed on the reference's coarse and wrinkled shapes and the per-triangle wrinkle transforms, "
                    "composed with the target's own pose, are solved for on T'_n (one factorization for all frames). "
                    "lambda 0 is the paper's Eq. 14, lambda > 0 its Eq. 15 (temporal consistency, frames in order). "
                    "Region gains scale what reaches the target in the target's own face regions (placed from its "
                    "model's 68 landmarks). Below `reference_low_frequencies` the displacement is the reference's own "
                    "(the least squares' residual spreads as a broad offset otherwise).");
    spec.input(kTargetNeutral, "T'_n, the (subdivided) target neutral")
        .input(kTargetFrames, "T'_e per frame (T'_n's topology)")
        .input(kReferenceNeutral, "the reference neutral the markers refer to")
        .input(kReferenceCoarse, "Ŝ_e per frame (reference topology)")
        .input(kReferenceWrinkled, "Ŝ_{e+w} per frame")
        .input(kTargetModel, "landmarks of the target (markers)")
        .input(kReferenceModel, "landmarks of the reference (markers)")
        .output(kFrames,
                "T'_{e+w} per frame, with the per-vertex 'wrinkle' displacement along T'_e's normals, T'_e itself as the "
                "vector property 'coarse', and 'reference_wrinkle', the reference's displacement at each vertex's "
                "point on it (0 where it says nothing): where the reference has wrinkles")
        .output(
            kMetrics,
            "registration_marker_rms, registration_surface_rms, registration_surface_max, "
            "registration_rejected_fraction (the target's neutral onto the reference's), temporal_jitter (mean RMS frame-to-frame change "
            "of the wrinkle displacement); at the reference's vertices that the target covers, the target's "
            "wrinkle interpolated over its triangles against the reference's: wrinkle_rms (RMS difference), "
            "reference_wrinkle_rms, wrinkle_kept (least-squares slope: 1 keeps the depth), "
            "reference_vertices_compared; frames; wrinkle_flipped and wrinkle_max_motion (T'_e -> T'_{e+w}, the "
            "worst frame, over the target's size): the plausibility check");
    wrinkle_transfer_params().declare(spec);
    gains_params("per-region gains on the transferred wrinkles, in the target's regions (the graphs' wrinkle_gain)").declare(spec);
    return check_params().declare(spec);
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort&) const override { region_gains_param(p); }
  // The gain at each vertex of the (subdivided) target neutral: its regions
  // from the target model's landmarks, which a subdivision keeps (input
  // vertices keep their indices). Empty when no gain is asked.
  static Eigen::VectorXd target_gain(ComputeContext& ctx, const Eigen::MatrixX3d& target_neutral) {
    const auto gains = region_gains_param(ctx.params());
    if (!any_region_gain(gains)) return {};
    if (!ctx.has(kTargetModel))
      throw std::runtime_error("param 'gains' needs input 'target_model': its 68 landmarks place the face regions on the target");
    try {
      return region_gain_field(face_regions(target_neutral, ctx.in(kTargetModel)->model.landmarks), gains);
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(fmt::format("param 'gains': the target's face regions: {}", e.what()));
    }
  }
  void compute(ComputeContext& ctx) const override {
    auto tn = ctx.in(kTargetNeutral);
    auto frames = ctx.in(kTargetFrames);
    auto rn = ctx.in(kReferenceNeutral);
    auto coarse = ctx.in(kReferenceCoarse);
    auto wrinkled = ctx.in(kReferenceWrinkled);
    if (coarse->size() != frames->size() || wrinkled->size() != frames->size())
      throw std::invalid_argument(fmt::format("{} target frames, {} coarse and {} wrinkled reference frames",
                                           frames->size(), coarse->size(), wrinkled->size()));
    const WrinkleTransferParams o = wrinkle_transfer_params().read(ctx.params());
    const auto markers =
        marker_pairs(ctx, {"target_markers", o.target_markers, kTargetModel}, {"reference_markers", o.reference_markers, kReferenceModel});
    const Eigen::MatrixX3i tF = triangles_of(tn->mesh), rF = triangles_of(rn->mesh);
    const Eigen::MatrixX3d tV = positions_of(tn->mesh), rV = positions_of(rn->mesh);
    const Eigen::MatrixXd uv = corner_uvs_of(tn->mesh);
    ctx.progress().update(0, double(frames->size()) + 1, "registering the target onto the reference");
    WrinkleTransfer wt(tF, tV, rF, rV, markers);
    wt.keep_reference_low_frequencies(o.reference_low_frequencies);
    WrinkleSequence sequence(wt, tF, Eigen::Index(tn->mesh.n_vertices()), o.lambda);
    sequence.set_gain(target_gain(ctx, tV));
    sequence.set_registration_jitter(o.registration_jitter, o.jitter_seed);
    std::vector<int> on_target, on_reference;
    for (auto [t, r] : markers) on_target.push_back(t), on_reference.push_back(r);
    const double target_size = face_size(tV, on_target), reference_size = face_size(rV, on_reference);
    double worst_flipped = 0, worst_motion = 0;
    for (size_t t = 0; t < frames->size(); ++t) {
      ctx.check_cancelled();
      const Eigen::MatrixX3d te = positions_of(frames->item<Mesh>(t)->mesh), se = positions_of(coarse->item<Mesh>(t)->mesh),
                             sew = positions_of(wrinkled->item<Mesh>(t)->mesh);
      const WrinkledFrame w = sequence.next(te, se, sew);
      // The wrinkles should move the target about as little as they move
      // the reference (relative to each one's size).
      const DeformationCheck made = check_deformation(tF, te, w.positions, target_size);
      worst_flipped = std::max(worst_flipped, made.flipped), worst_motion = std::max(worst_motion, made.max_motion);
      apply_verdict(ctx, judge(made, {}, check_deformation(rF, se, sew, reference_size)), fmt::format("frame {}'s T'_{{e+w}}", t),
                    "the target and the reference disagree in units or winding, or the registration failed");
      auto mesh = std::make_shared<Mesh>();
      mesh->mesh = mesh_from_arrays(tF, w.positions, uv);
      auto h = mesh->add_scalar_property("wrinkle");
      // T'_e rides along, so a viewer can show the frame without wrinkles
      // (the run page's toggle) and a PLY export carries both.
      auto hc = mesh->add_vector_property("coarse");
      auto hr = mesh->add_scalar_property("reference_wrinkle");
      for (auto v : mesh->mesh.vertices()) {
        mesh->mesh.property(h, v) = w.displacement[v.idx()];
        mesh->mesh.property(hr, v) = w.reference[v.idx()];
        mesh->mesh.property(hc, v) = OpenMesh::Vec3d(te(v.idx(), 0), te(v.idx(), 1), te(v.idx(), 2));
      }
      // To the cache now: the frames are never all in memory.
      ctx.append_frame(kFrames, std::move(mesh), frames->time_of(t));
      ctx.progress().update(double(t) + 2, double(frames->size()) + 1, "frames");
    }
    auto m = std::make_shared<Metrics>();
    // A target reaching past the reference (neck, scalp) floats there; the
    // warning says how much.
    report_registration(*m, ctx.log(), wt.registration());
    const WrinkleComparison& comparison = sequence.comparison();
    m->set("temporal_jitter", sequence.temporal_jitter());
    m->set("wrinkle_rms", comparison.error_rms());
    m->set("reference_wrinkle_rms", comparison.reference_rms());
    m->set("wrinkle_kept", comparison.kept());
    m->set("reference_vertices_compared", comparison.samples / std::max<double>(1.0, double(frames->size())));
    m->set("frames", double(frames->size()));
    m->set("wrinkle_flipped", worst_flipped);
    m->set("wrinkle_max_motion", worst_motion);
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(WrinkleTransferNode);

}  // namespace furrow
