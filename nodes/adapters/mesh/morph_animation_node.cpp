// mesh.morph_animation: a face that has morph targets of its own (a glTF
// face rigged as blendshapes: ARKit's 52, a DCC tool's) performs the
// animation with them, T_e = T + sum_k w_k D_k, rather than borrowing the
// donor's expressions by deformation transfer (Eq. 11). Beside the frames it
// passes the donor's animation on only where the face does not perform it,
// so that lib/target_mesh.yaml computes one of the two routes, never both.
#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>

#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/stages/mesh_io/mesh_file.h"
#include "nodes/stages/performance/keyframe_track.h"
#include "nodes/adapters/shared/animation_params.h"
#include "nodes/stages/performance/arkit_csv.h"
#include "nodes/stages/performance/track_to_expressions.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {

// Whose targets perform, before the animation's params.
struct UseOption {
  std::string use = "auto";
};

const ParamBinding<UseOption>& use_params() {
  static const auto b = ParamBinding<UseOption>().choice(
      "use", &UseOption::use, {"auto", "own", "borrowed"},
      "own: the face's targets (an error without any the animation moves); borrowed: the donor's by Eq. 11");
  return b;
}

}  // namespace

class MorphAnimationNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr In<Seq<Vector>> kExpressions{"expressions"};
  static constexpr Out<Mesh> kNeutral{"neutral"};
  static constexpr Out<Seq<Mesh>> kFaces{"faces"};
  static constexpr Out<Seq<Vector>> kBorrowed{"borrowed"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    NodeSpec spec("mesh.morph_animation", "1",
                    "A face with morph targets of its own (vector properties morph_NAME, from a glTF file) performing "
                    "the animation with them: each frame the neutral plus the targets' offsets by the frame's weights. "
                    "The animation is a performance (an ARKit CSV or a glTF clip, resampled to `fps`) or keyframes, "
                    "names matched as face.expression_animation matches them (ARKit's BrowInnerUp drives browInnerUp_L "
                    "and _R; keyframes' browInnerUp_L and _R drive one browInnerUp). `use: auto` performs with the "
                    "face's targets where it has any that the animation moves, else passes the donor's animation "
                    "(`expressions`) on to be borrowed.");
    spec.input(kMesh, "the face's neutral, with its morph targets as vector properties morph_NAME")
        .input(kExpressions, "the donor's animation (face.expression_animation), passed on where borrowed")
        .output(kNeutral, "the neutral without the morph properties (what the stages downstream take)")
        .output(kFaces, "the frames the face performs itself (none where it borrows)")
        .output(kBorrowed, "the donor's animation where the face borrows it (none where it performs)")
        .output(kMetrics, "morph_targets, morph_own (1: performed with its targets), morph_frames, morph_matched, morph_unmatched");
    return animation_params().declare(use_params().declare(spec));
  }

  void compute(ComputeContext& ctx) const override {
    const auto face = ctx.in(kMesh);
    const std::string prefix = kMorphPrefix;
    std::vector<std::string> names;  // the face's targets, in Furrow's spelling
    std::vector<OpenMesh::VPropHandleT<OpenMesh::Vec3d>> handles;
    auto neutral = std::make_shared<Mesh>(*face);
    for (const auto& [name, h] : face->vector_props)
      if (name.rfind(prefix, 0) == 0) {
        names.push_back(rig_expression_name(name.substr(prefix.size())));
        handles.push_back(h);
        neutral->remove_vector_property(name);
      }
    const WeightTrack track = animation(ctx);
    std::vector<std::string> unused;
    const Eigen::MatrixXd w = track_to_expressions(track, names, unused);
    std::vector<std::string> moving, matched;
    for (size_t k = 0; k < track.names.size(); ++k)
      if (track.weights.rows() && track.weights.col(Eigen::Index(k)).cwiseAbs().maxCoeff() > 0) moving.push_back(track.names[k]);
    for (const std::string& n : moving)
      if (std::find(unused.begin(), unused.end(), n) == unused.end()) matched.push_back(n);

    const std::string use = use_params().read(ctx.params()).use;
    const bool own = use == "own" || (use == "auto" && !names.empty() && !matched.empty());
    auto metrics = std::make_shared<Metrics>();
    metrics->set("morph_targets", double(names.size()));
    metrics->set("morph_own", own ? 1.0 : 0.0);
    metrics->set("morph_matched", double(matched.size()));
    metrics->set("morph_unmatched", double(unused.size()));
    auto faces = std::make_shared<Sequence>();
    faces->elem_type = "mesh";
    auto borrowed = std::make_shared<Sequence>();
    borrowed->elem_type = "vector";
    if (own) {
      if (names.empty())
        throw std::runtime_error("use: own, but the face has no morph targets of its own (a glTF file's; use: auto or borrowed "
                                 "borrows the donor's expressions by Eq. 11)");
      if (matched.empty())
        throw std::runtime_error(fmt::format("use: own, but the animation moves none of the face's {} morph targets (it moves: {}; "
                                             "the face has: {})", names.size(), fmt::join(moving, ", "), fmt::join(names, ", ")));
      if (!unused.empty())
        ctx.log().warn(fmt::format("{} name(s) move in the animation that the face has no morph target for: {}", unused.size(),
                                   fmt::join(unused, ", ")));
      ctx.log().info(fmt::format("the face performs {} frames with its own morph targets ({} of {} moved)", w.rows(), matched.size(), names.size()));
      for (Eigen::Index f = 0; f < w.rows(); ++f) {
        auto frame = std::make_shared<Mesh>(*neutral);
        for (auto v : frame->mesh.vertices()) {
          TriMesh::Point p = face->mesh.point(v);
          for (size_t k = 0; k < handles.size(); ++k)
            if (const double wk = w(f, Eigen::Index(k)); wk != 0) p += wk * face->mesh.property(handles[k], v);
          frame->mesh.set_point(v, p);
        }
        faces->push_back(frame);
        faces->times.push_back(track.times[size_t(f)]);
      }
      metrics->set("morph_frames", double(w.rows()));
    } else {
      if (!names.empty())
        ctx.log().info(fmt::format("the face's {} morph targets are not used (use: {}; the animation moves {} of them): its "
                                   "expressions are borrowed from the donor", names.size(), use, matched.size()));
      const auto donor = ctx.in(kExpressions);
      for (size_t i = 0; i < donor->size(); ++i) {
        borrowed->push_from(*donor, i);
        if (!donor->times.empty()) borrowed->times.push_back(donor->times[i]);
      }
      metrics->set("morph_frames", 0.0);
    }
    ctx.out(kNeutral, std::move(neutral));
    ctx.out(kFaces, std::move(faces));
    ctx.out(kBorrowed, std::move(borrowed));
    ctx.out(kMetrics, std::move(metrics));
  }

 private:
  static WeightTrack animation(ComputeContext& ctx) {
    const AnimationParams a = animation_params().read(ctx.params());
    if (auto track = performance_param(ctx, a)) return *track;
    return keyframe_track(a.keyframes, a.transition, a.hold, a.fps);
  }
};
FURROW_NODE(MorphAnimationNode);

}  // namespace furrow
