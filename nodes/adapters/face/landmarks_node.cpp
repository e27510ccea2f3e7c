// face.complete_landmarks: a face's 68 landmarks from a few given ones, by
// registering a reference that has all of them (complete_landmarks.h).
#include <algorithm>
#include <fmt/format.h>

#include "base/geometry/face_size.h"
#include "base/geometry/mesh_arrays.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/metrics.h"
#include "nodes/adapters/shared/registration_metrics.h"
#include "nodes/stages/registration/complete_landmarks.h"
#include "nodes/values/face_model_value.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {

// The landmarks as the picture shows them: a small disc around each (a
// single vertex of a dense mesh is a pixel): -1 where given, 1 where found,
// blue and red in render.mesh's diverging colours.
void mark_landmarks(Mesh& marked, const Eigen::MatrixX3d& V, const LandmarkCompletion& c, double radius) {
  auto h = marked.add_scalar_property("landmark");
  for (auto v : marked.mesh.vertices()) marked.mesh.property(h, v) = 0;
  for (size_t k = 0; k < c.landmarks.size(); ++k) {
    if (c.landmarks[k] < 0) continue;
    const Eigen::RowVector3d at = V.row(c.landmarks[k]);
    for (Eigen::Index v = 0; v < V.rows(); ++v)
      if ((V.row(v) - at).norm() <= radius || v == c.landmarks[k])
        marked.mesh.property(h, TriMesh::VertexHandle(int(v))) = c.found[k] ? 1 : -1;
  }
}

// The found landmarks that landed farther than `limit` × the landmarks'
// spread from the reference's (it floats past the face) taken out, with a
// warning; the metrics of what is left.
void drop_far_landmarks(LandmarkCompletion& c, double limit, double spread, int n_given, Logger& log, Metrics& m) {
  double sum = 0, worst = 0;
  int found = 0;
  std::vector<std::string> far;
  for (size_t k = 0; k < c.landmarks.size(); ++k) {
    if (!c.found[k]) continue;
    if (c.residual[k] > limit * spread) {
      far.push_back(std::to_string(k));
      c.landmarks[k] = -1, c.found[k] = false;
      continue;
    }
    ++found, sum += c.residual[k], worst = std::max(worst, c.residual[k]);
  }
  if (!far.empty())
    log.warn(fmt::format("landmarks {} landed off the face (residual above {:.0f}% of the landmarks' spread) and "
                         "are left out: the mesh may not reach there (give them if it does)",
                         fmt::join(far, ", "), 100 * limit));
  m.set("landmarks_given", double(n_given));
  m.set("landmarks_found", double(found));
  m.set("landmarks_left_out", double(far.size()));
  m.set("landmark_residual_mean", found ? sum / found : 0.0);
  m.set("landmark_residual_max", worst);
}

// How the landmarks were found without markers: the search's fits and how
// far the reference bent.
void search_metrics(const LandmarkCompletion& c, const std::vector<ReferenceArticulation>& articulations, Logger& log, Metrics& m) {
  m.set("landmarks_automatic", c.automatic ? 1.0 : 0.0);
  if (c.automatic) {
    m.set("landmark_search_fit", c.alignment.fit);
    m.set("landmark_search_inner_fit", c.alignment.inner_fit);
    m.set("landmark_search_runner_up", c.alignment.runner_up_fit);
  }
  for (size_t i = 0; i < c.articulation_weights.size(); ++i) {
    m.set("landmark_search_bent_" + articulations[i].name, c.articulation_weights[i]);
    if (c.articulation_weights[i] > 0)
      log.info(fmt::format("the reference bent by {} at {:.3g} to fit the face", articulations[i].name, c.articulation_weights[i]));
  }
}

struct CompletionParams {
  std::string loose_fit = "fail";
  std::vector<std::string> articulations = kReferenceArticulations;
  double residual_limit = 0.1;
};

const ParamBinding<CompletionParams>& completion_params() {
  using P = CompletionParams;
  static const auto b = ParamBinding<P>()
                            .choice("loose_fit", &P::loose_fit, {"fail", "warn"},
                                    "with fewer than 5 given, a markerless search that fits the reference's inner face loosely "
                                    "(under 0.8: a real face against the procedural reference, whose landmarks come out about 1 cm "
                                    "off and move wrinkles with them) stops with the reason (fail), or goes on with a warning (warn)")
                            .add("articulations", &P::articulations,
                                 "the reference's expressions it may be bent by before it is registered (from where the search "
                                 "or the given landmarks placed it), each at a weight 0-1 (those it has; [] for none): a closed "
                                 "reference on an open mouth puts the chin and lower lip on the lips (ICT people with the jaw open "
                                 "and eyes closed: 4.4 cm off at worst unbent, 0.75 bent)")
                            .add("residual_limit", &P::residual_limit,
                                 "a found landmark farther than this from where the reference's landed, as a "
                                 "fraction of the landmarks' spread, is left out (-1) with a warning: the "
                                 "reference's point floats past the face (a jaw line past a mask's border), "
                                 "and as a marker it would pull the face there",
                                 0, 1e9);
  return b;
}

}  // namespace

class CompleteLandmarksNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr In<FaceModelValue> kReference{"reference"};
  static constexpr OptionalIn<Vector> kSourceVertex{"source_vertex"};
  static constexpr Out<FaceModelValue> kModelOut{"model"};
  static constexpr Out<Vector> kLandmarks{"landmarks"};
  static constexpr Out<Vector> kResidual{"residual"};
  static constexpr Out<Mesh> kMarked{"marked"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return completion_params().declare(
        NodeSpec("face.complete_landmarks", "6",
                 "A face's 68 iBUG landmarks from a few given ones (face.from_mesh's), or from none: the reference "
                 "model's neutral, which has all 68, is registered onto the face with the given pairs as markers, "
                 "and each missing landmark is the face's vertex nearest to where the reference's landed. With fewer "
                 "than 5 given, the face is first found without markers (every way of laying the reference's "
                 "principal axes on the mesh's, ICP from each, the best fit kept) and every landmark guessed from "
                 "there, and the reference bent by its own jaw opening and blinks as far as the face's (a face scanned with "
                 "its mouth open or its eyes closed). Export `landmarks` (a CSV or .npy of vertex indices) to check and correct them, and "
                 "render "
                 "`marked` with property landmark to see where they are.")
            .input(kModel, "the face with the landmarks it has (-1 for the rest; none at all is allowed)")
            .input(kReference, "a model with all 68 landmarks (e.g. face.procedural)")
            .input(kSourceVertex,
                   "each vertex's index in the file the face came from (mesh.load's, mesh.split_pieces'): `landmarks` is "
                   "then written in the file's indices, as a user gives them back")
            .output(kModelOut, "the face with every landmark the reference has")
            .output(kLandmarks,
                    "the 68 vertex indices (in the file's, with source_vertex; -1 where the reference has none either, or "
                    "it landed off the face)")
            .output(kResidual,
                    "per landmark, the face's units: the registered reference landmark to the vertex chosen (0 where given, "
                    "-1 where there is none)")
            .output(kMarked,
                    "the face with a per-vertex 'landmark' property: -1 around given landmarks, 1 around found ones "
                    "(render.mesh with property landmark, range 1: blue and red)")
            .output(kMetrics,
                    "landmarks_given, landmarks_found, landmarks_left_out, landmark_residual_mean and _max (the face's units, "
                    "over those found), "
                    "landmarks_automatic (1: fewer than 5 given), landmark_search_fit, _inner_fit and _runner_up (the "
                    "markerless search's fit, 0-1, over the whole reference and its inner face, and the best one "
                    "elsewhere), landmark_search_bent_NAME (the weight the reference was bent by, per articulation it "
                    "has), registration_*"));
  }
  void compute(ComputeContext& ctx) const override {
    const CompletionParams o = completion_params().read(ctx.params());
    auto face = ctx.in(kModel);
    const FaceModel& fm = face->model;
    const FaceModel& rm = ctx.in(kReference)->model;
    if (rm.landmarks.empty()) throw std::invalid_argument("the reference model has no landmarks");
    std::vector<int> given = fm.landmarks;
    given.resize(rm.landmarks.size(), -1);
    const Eigen::MatrixX3d V = positions_of(fm.neutral);
    std::vector<ReferenceArticulation> articulations;
    for (const std::string& name : o.articulations)
      if (const int e = rm.expression_index(name); e >= 0) articulations.push_back({name, rows_of(rm.expression_deltas.col(e))});
    LandmarkCompletion c;
    try {
      c = complete_landmarks(triangles_of(rm.neutral), positions_of(rm.neutral), rm.landmarks, triangles_of(fm.neutral), V, given,
                             articulations);
    } catch (const NoFaceFits& e) {
      // No place fits this reference: the other one may (ICT-FaceKit's real
      // face and the procedural one differ in extent and shape).
      throw NoFaceFits(fmt::format("{}; or find them with the other reference face (the transfer graphs: --set "
                                   "landmark_reference=donor, or =ict)",
                                   e.what()));
    }
    auto m = std::make_shared<Metrics>();
    if (c.registered) report_registration(*m, ctx.log(), c.registration);
    check_fit(ctx, c, o.loose_fit == "fail");
    // The landmarks' spread: the face's size, whatever its units.
    std::vector<int> all;
    for (int v : c.landmarks)
      if (v >= 0) all.push_back(v);
    const double spread = face_size(V, all);
    const int n_given = int(std::count_if(given.begin(), given.end(), [](int v) { return v >= 0; }));
    drop_far_landmarks(c, o.residual_limit, spread, n_given, ctx.log(), *m);
    search_metrics(c, articulations, ctx.log(), *m);
    auto model = std::make_shared<FaceModelValue>(*face);
    model->model.landmarks = c.landmarks;
    ctx.out(kModelOut, std::move(model));
    write_lists(ctx, c, V.rows());
    auto marked = std::make_shared<Mesh>();
    marked->mesh = fm.neutral;
    mark_landmarks(*marked, V, c, kMarkRadius * spread);
    ctx.out(kMarked, std::move(marked));
    ctx.out(kMetrics, std::move(m));
  }

 private:
  // Landmarks found without markers on a face the reference fits loosely
  // are rough: an error or a warning (loose_fit) saying what to give.
  static void check_fit(ComputeContext& ctx, const LandmarkCompletion& c, bool fail) {
    if (!c.automatic || c.alignment.inner_fit >= kCloseFaceFit) return;
    const std::string why = fmt::format(
        "the reference fits this face's inner face loosely (fit {:.2f}, under {}): landmarks found without markers would be "
        "rough (the procedural reference on a real face: about 1 cm off, and the wrinkles with them); give at least 5 (e.g. "
        "the outer eye corners 36 and 45, the nose tip 30, the mouth corners 48 and 54: the rest are found from them; "
        "`furrow pick MESH` writes a page to click them on, and the run page links one; the transfer graphs: --set "
        "target_landmarks_file=FILE, the CSV it saves: 68 vertex indices in iBUG order, -1 where unknown), "
        "use a real face as the reference (the transfer graphs: --set landmark_reference=ict), or take rough ones "
        "({}; the transfer graphs: --set target_landmarks_loose=warn)",
        c.alignment.inner_fit, kCloseFaceFit, ctx.set_advice("loose_fit", "warn"));
    if (fail) throw std::invalid_argument(why);
    ctx.log().warn(why);
  }

  // The landmark list (in the file's vertex indices where source_vertex
  // says them) and each one's residual, -1 where there is none.
  static void write_lists(ComputeContext& ctx, const LandmarkCompletion& c, Eigen::Index vertices) {
    Eigen::VectorXd list(Eigen::Index(c.landmarks.size())), residual(Eigen::Index(c.landmarks.size()));
    auto source = ctx.has(kSourceVertex) ? ctx.in(kSourceVertex) : nullptr;
    if (source && source->value.size() != vertices)
      throw std::invalid_argument(fmt::format("input 'source_vertex' has {} entries for a face of {} vertices", source->value.size(), vertices));
    for (size_t k = 0; k < c.landmarks.size(); ++k) {
      const int v = c.landmarks[k];
      list[Eigen::Index(k)] = v < 0 ? -1.0 : source ? source->value[v] : double(v);
      residual[Eigen::Index(k)] = v < 0 ? -1 : c.residual[k];
    }
    ctx.out(kLandmarks, std::make_shared<Vector>(std::move(list)));
    ctx.out(kResidual, std::make_shared<Vector>(std::move(residual)));
  }

  // The marks' radius, a fraction of the landmarks' spread (about 3 mm on a face).
  static constexpr double kMarkRadius = 0.06;
};
FURROW_NODE(CompleteLandmarksNode);

}  // namespace furrow
