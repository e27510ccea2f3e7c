// bilinear.fit_identity (one identity per subject over all its frames) and
// bilinear.fit (per frame: the expression for that identity, or both vectors
// when each frame is fitted on its own).
#include <algorithm>
#include <atomic>
#include <fmt/format.h>
#include <map>
#include <tbb/parallel_for.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/stages/bilinear/fit.h"
#include "nodes/values/bilinear_value.h"
#include "nodes/values/face_frame_value.h"

namespace furrow {

namespace {

// The fitting params both nodes take (fit_options() turns them into the
// fit's FitOptions, whose markers are vertex indices).
struct FitParams {
  std::string markers = "landmarks";
  double marker_noise = 0.03;
  double identity_prior = 1;
  double expression_prior = 1;
  int iterations = 200;
};

const ParamBinding<FitParams>& fit_params() {
  using P = FitParams;
  static const auto b = ParamBinding<P>()
                            .choice("markers", &P::markers, {"landmarks", "dense", "all"},
                                    "fit on the model's landmark vertices, on about 1,000 vertices spread over the face (dense: "
                                    "the shape the landmarks miss, with a sixth of all's vertices on the procedural face), or on all")
                            .add("marker_noise", &P::marker_noise,
                                 "expected RMS error of a marker coordinate, model units (sets the prior's weight; 0: no prior)", 0, 1e6)
                            .add("identity_prior", &P::identity_prior, "multiplies the identity prior's weight", 0, 1e6)
                            .add("expression_prior", &P::expression_prior, "multiplies the expression prior's weight", 0, 1e6)
                            .add("iterations", &P::iterations, "most iterations", 1, 10000);
  return b;
}

// bilinear.fit_identity's own param, after the fitting ones.
struct IdentityFramesOption {
  int identity_frames = 0;
};

const ParamBinding<IdentityFramesOption>& identity_frames_params() {
  static const auto b = ParamBinding<IdentityFramesOption>().add(
      "identity_frames", &IdentityFramesOption::identity_frames,
      "after the markers' fit, each subject's identity solved again on about 1,000 vertices spread over the "
      "face (markers dense) over its this many most neutral frames (0: markers only); for captures in the "
      "model's topology, whose landmarks leave most of the face's shape unseen",
      0, 1000);
  return b;
}

// bilinear.fit's own param, before the fitting ones.
struct IdentitySourceOption {
  std::string identity = "subject";
};

const ParamBinding<IdentitySourceOption>& identity_source_params() {
  static const auto b = ParamBinding<IdentitySourceOption>().choice(
      "identity", &IdentitySourceOption::identity, {"subject", "frame"},
      "subject: the frame's subject identity (bilinear.fit_identity) | frame: fit one for this frame");
  return b;
}

// About 1,000 vertices spread over the face: every k-th (the models'
// vertices run row by row over the face, so a stride samples all of it).
std::vector<int> dense_markers(int vertices) {
  const int stride = std::max(1, vertices / 1000);
  std::vector<int> out;
  for (int v = 0; v < vertices; v += stride) out.push_back(v);
  return out;
}

FitOptions fit_options(const ComputeContext& ctx, const BilinearModelValue& bm) {
  const FitParams p = fit_params().read(ctx.params());
  FitOptions o;
  o.identity_markers = dense_markers(bm.model.vertices);
  if (p.markers == "dense") {
    o.markers = o.identity_markers;
  } else if (p.markers == "landmarks") {
    if (bm.landmarks.empty())
      throw std::runtime_error("the bilinear model has no landmarks: fit on its vertices (" + ctx.set_advice("markers", "dense") + ")");
    for (int l : bm.landmarks)
      if (l >= 0) o.markers.push_back(l);  // -1: a landmark the source lacks
  }
  o.marker_noise = p.marker_noise;
  o.identity_prior = p.identity_prior;
  o.expression_prior = p.expression_prior;
  o.max_iterations = p.iterations;
  return o;
}

const Eigen::MatrixX3d& coarse_of(const FaceFrameValue& f) {
  if (f.frame.coarse.size() == 0)
    throw std::runtime_error(fmt::format("frame {} of {} has no coarse geometry to fit", f.frame.source_frame, f.frame.subject));
  return f.frame.coarse;
}

}  // namespace

class FitIdentityNode final : public Node {
  static constexpr In<BilinearModelValue> kBilinear{"bilinear"};
  static constexpr In<Seq<FaceFrameValue>> kFrames{"frames"};
  static constexpr Out<Seq<FaceFrameValue>> kFramesOut{"frames"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    NodeSpec spec("bilinear.fit_identity", "3",
                  "One identity vector per subject over all of its frames, as the paper fits its captures (section 4: "
                  "one identity per individual, one expression per frame): frames grouped by subject, each subject's "
                  "identity solved over every frame's markers at once, alternating with the frames' expressions and "
                  "alignments. Feed its frames to bilinear.fit (identity: subject) for the per-frame expressions.");
    spec.input(kBilinear, "the bilinear model")
        .input(kFrames, "the frames (with coarse positions), any number of subjects")
        .output(kFramesOut, "the same frames carrying their subject's identity (and the joint fit's expression)")
        .output(kMetrics,
                "fit_subjects; fit_identity_marker_rms (RMS over all frames' markers with one identity per subject) "
                "against fit_frame_identity_marker_rms (each frame its own identity: the error one identity adds); "
                "fit_identity_spread (RMS distance, model units, between each frame's own-identity neutral face and "
                "its subject's: the identity jitter per-frame fitting had); fit_identity_iterations (mean)");
    return identity_frames_params().declare(fit_params().declare(spec));
  }
  void compute(ComputeContext& ctx) const override {
    auto bm = ctx.in(kBilinear);
    auto frames = ctx.in(kFrames);
    FitOptions o = fit_options(ctx, *bm);
    o.identity_frames = identity_frames_params().read(ctx.params()).identity_frames;
    std::vector<std::string> order;
    std::map<std::string, std::vector<size_t>> by_subject;
    for (size_t i = 0; i < frames->size(); ++i) {
      // A copy: the frame may live only as long as the pointer item() returns.
      const std::string s = frames->item<FaceFrameValue>(i)->frame.subject;
      if (!by_subject.count(s)) order.push_back(s);
      by_subject[s].push_back(i);
    }
    const Eigen::VectorXd neutral = bm->model.u_exp.row(bm->model.neutral_expression).transpose();
    // Subjects are independent: fitted in parallel, gathered in order.
    std::vector<SubjectFit> fits(order.size());
    std::atomic<int> done{0};
    tbb::parallel_for(size_t(0), order.size(), [&](size_t k) {
      ctx.check_cancelled();
      std::vector<Eigen::MatrixX3d> targets;
      for (size_t i : by_subject.at(order[k])) targets.push_back(coarse_of(*frames->item<FaceFrameValue>(i)));
      fits[k] = fit_bilinear_subject(bm->model, targets, o);
      ctx.progress().update(double(++done), double(order.size()), "subjects");
    });
    double sq = 0, own_sq = 0, spread_sq = 0, iterations = 0;
    // Where frame i's fit is: subject k, its j-th frame.
    std::vector<std::pair<size_t, size_t>> fit_of(frames->size());
    for (size_t k = 0; k < order.size(); ++k) {
      const std::vector<size_t>& idx = by_subject[order[k]];
      const SubjectFit& fit = fits[k];
      const Eigen::MatrixX3d subject_face = bm->model.face(fit.w_id, neutral);
      for (size_t j = 0; j < idx.size(); ++j) {
        fit_of[idx[j]] = {k, j};
        const double d = rms_distance(bm->model.face(fit.frame_identities[j], neutral), subject_face);
        spread_sq += d * d;
      }
      sq += fit.marker_rms * fit.marker_rms * double(idx.size());
      own_sq += fit.frame_identity_marker_rms * fit.frame_identity_marker_rms * double(idx.size());
      iterations += fit.iterations;
      ctx.log().info(fmt::format("{}: {} frames, marker RMS {:.4g} with one identity, {:.4g} with one per frame, {} rounds",
                                 order[k], idx.size(), fit.marker_rms, fit.frame_identity_marker_rms, fit.iterations));
    }
    const double n = std::max<double>(1.0, double(frames->size()));
    auto m = std::make_shared<Metrics>();
    m->set("fit_subjects", double(order.size()));
    m->set("fit_identity_marker_rms", std::sqrt(sq / n));
    m->set("fit_frame_identity_marker_rms", std::sqrt(own_sq / n));
    m->set("fit_identity_spread", std::sqrt(spread_sq / n));
    m->set("fit_identity_iterations", iterations / std::max<double>(1.0, double(order.size())));
    // The frames in their order, each to the cache as it is made: a long
    // capture is never held.
    for (size_t i = 0; i < frames->size(); ++i) {
      const auto [k, j] = fit_of[i];
      auto f = std::make_shared<FaceFrameValue>(*frames->item<FaceFrameValue>(i));
      f->fit_identity = fits[k].w_id, f->fit_expression = fits[k].frames[j].w_exp, f->fit_rms = fits[k].frames[j].marker_rms;
      ctx.append_frame(kFramesOut, std::move(f), frames->time_of(i));
    }
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(FitIdentityNode);

class FitBilinearNode final : public Node {
  static constexpr In<BilinearModelValue> kBilinear{"bilinear"};
  static constexpr In<FaceFrameValue> kFrame{"frame"};
  static constexpr OptionalIn<FaceFrameValue> kIdentity{"identity"};
  static constexpr Out<FaceFrameValue> kFrameOut{"frame"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    NodeSpec spec("bilinear.fit", "5",
                  "Fits the bilinear model to a frame's coarse face: identity subject (the paper's way) keeps the "
                  "identity bilinear.fit_identity gave the frame's subject and fits the expression (Eq. 13) with the "
                  "alignment; identity frame fits both vectors on this frame alone (Eq. 12 with the neutral "
                  "expression, then Eq. 13, then jointly until converged). Umeyama similarity, regularised least "
                  "squares on the landmark markers or all vertices. Run it with foreach over frames. With input "
                  "'identity' (identity subject), the identity is that frame's: e.g. the face's neutral fitted on every "
                  "vertex, as Eq. 12 fits a target at rest before Eq. 13 fits its expressions.");
    spec.input(kBilinear, "the bilinear model")
        .input(kFrame, "the frame (with coarse positions; with identity subject, from bilinear.fit_identity)")
        .input(kIdentity, "a fitted frame whose identity this frame takes (identity subject; optional)")
        .output(kFrameOut, "the frame with fitted identity and expression vectors")
        .output(kMetrics, "fit_marker_rms, fit_vertex_rms (after alignment, model units), fit_iterations");
    return fit_params().declare(identity_source_params().declare(spec));
  }
  void compute(ComputeContext& ctx) const override {
    auto bm = ctx.in(kBilinear);
    auto in = ctx.in(kFrame);
    const Eigen::MatrixX3d& target = coarse_of(*in);
    const FitOptions o = fit_options(ctx, *bm);
    FitResult r;
    if (identity_source_params().read(ctx.params()).identity == "subject") {
      // The identity of input 'identity' where connected, else the frame's own subject's.
      const auto given = ctx.has(kIdentity) ? ctx.in(kIdentity) : in;
      if (given->fit_identity.size() == 0)
        throw std::runtime_error(
            given != in ? fmt::format("input 'identity' (frame {} of {}) carries no fitted identity: fit it first",
                                      given->frame.source_frame, given->frame.subject)
                        : fmt::format("frame {} of {} carries no subject identity: pass the frames through "
                                      "bilinear.fit_identity first, or fit each frame's own ({})",
                                      in->frame.source_frame, in->frame.subject, ctx.set_advice("identity", "frame")));
      r = fit_bilinear_expression(bm->model, target, given->fit_identity, o);
    } else {
      if (ctx.has(kIdentity))
        throw std::runtime_error("input 'identity' is connected, but identity is frame: " + ctx.set_advice("identity", "subject"));
      r = fit_bilinear(bm->model, target, o);
    }
    // Error over every vertex, target aligned into the model's frame.
    Eigen::MatrixX3d aligned(target.rows(), 3);
    for (Eigen::Index v = 0; v < target.rows(); ++v) aligned.row(v) = r.target_to_model.apply(target.row(v).transpose()).transpose();
    const double vertex_rms = rms_distance(bm->model.face(r.w_id, r.w_exp), aligned);
    auto out = std::make_shared<FaceFrameValue>(*in);
    out->fit_identity = r.w_id, out->fit_expression = r.w_exp, out->fit_rms = r.marker_rms;
    auto m = std::make_shared<Metrics>();
    m->set("fit_marker_rms", r.marker_rms);
    m->set("fit_vertex_rms", vertex_rms);
    m->set("fit_iterations", r.iterations);
    ctx.out(kFrameOut, std::move(out));
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(FitBilinearNode);

}  // namespace furrow
