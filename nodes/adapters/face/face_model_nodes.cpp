// Face-model sources and instances as nodes: face.procedural, face.ict,
// face.facewarehouse, face.subjects, face.instance.
#include <cmath>
#include <filesystem>
#include <fmt/format.h>
#include <map>
#include <random>

#include "base/geometry/face_facing.h"
#include "base/geometry/mesh_arrays.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/sequence.h"
#include "nodes/adapters/shared/subject_inputs.h"
#include "nodes/stages/face_model/facewarehouse.h"
#include "nodes/stages/face_model/ict_facekit.h"
#include "nodes/stages/face_model/landmark_file.h"
#include "nodes/stages/face_model/procedural_face.h"
#include "nodes/values/face_model_value.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace fs = std::filesystem;

namespace {

// ICT-FaceKit is the user's own copy, never bundled: where it is, and how a
// folder is told to be one.
constexpr const char* kWhereIctFaceKitIs =
    "the public ICT-FaceKit repository (MIT; git clone https://github.com/ICT-VGL/ICT-FaceKit, its FaceXModel folder)";
bool has_ict_facekit(const fs::path& folder) { return fs::exists(folder / "vertex_indices.json"); }

}  // namespace

namespace {

// face.procedural's param is the generator's own options struct (its default, 108 rows).
const ParamBinding<ProceduralFaceOptions>& procedural_face_params() {
  static const auto b = ParamBinding<ProceduralFaceOptions>().add("rows", &ProceduralFaceOptions::rows,
                                                                  "grid rows over the face height (108: about 6,100 vertices)", 24, 2000);
  return b;
}

}  // namespace

class ProceduralFaceNode final : public Node {
  static constexpr Out<FaceModelValue> kModel{"model"};

 public:
  static NodeSpec describe() {
    return procedural_face_params().declare(
        NodeSpec("face.procedural", "2",
                 "The embedded default face model: a procedural human face (height field over its own UV square) "
                 "with 37 identity modes, 30 ARKit-style expressions and 68 landmarks, in cm.")
            .output(kModel, "the face model"));
  }
  void compute(ComputeContext& ctx) const override {
    auto v = std::make_shared<FaceModelValue>(make_procedural_face(procedural_face_params().read(ctx.params())));
    ctx.log().info(v->summary());
    ctx.out(kModel, std::move(v));
  }
};
FURROW_NODE(ProceduralFaceNode);

namespace {

struct FaceFromMeshOptions {
  std::string name = "mesh";
  std::vector<double> landmarks = {};
  std::string landmarks_file = std::string();
};

const ParamBinding<FaceFromMeshOptions>& face_from_mesh_params() {
  static const auto b =
      ParamBinding<FaceFromMeshOptions>()
          .add("name", &FaceFromMeshOptions::name, "the model's name")
          .add("landmarks", &FaceFromMeshOptions::landmarks, "68 vertex indices in iBUG order, -1 for a missing point (or empty)")
          .path("landmarks_file", &FaceFromMeshOptions::landmarks_file,
                "the same list from a file instead (CSV or text: numbers separated by commas, spaces or newlines; "
                "or .npy), e.g. the one face.complete_landmarks wrote out, corrected");
  return b;
}

}  // namespace

// A face that comes as a bare mesh (e.g. MediaPipe's canonical face) as a
// face model without modes, so its landmarks can serve as markers.
class FaceFromMeshNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr OptionalIn<Vector> kSourceVertex{"source_vertex"};
  static constexpr Out<FaceModelValue> kModel{"model"};

 public:
  static NodeSpec describe() {
    return face_from_mesh_params().declare(
        NodeSpec("face.from_mesh", "3",
                 "A mesh as a face model without identity or expression modes, with landmark vertex indices in the "
                 "iBUG 68 order (-1 where the mesh has no such point; pairs with -1 are left out of registrations), "
                 "so a face known only as a mesh can be a registration or transfer target.")
            .input(kMesh, "the neutral face")
            .input(kSourceVertex,
                   "each vertex's index in the file the landmarks were written against (mesh.load's source_vertex); "
                   "default: the mesh's own indices")
            .output(kModel, "the face model"));
  }
  void compute(ComputeContext& ctx) const override {
    const FaceFromMeshOptions o = face_from_mesh_params().read(ctx.params());
    auto v = std::make_shared<FaceModelValue>();
    FaceModel& fm = v->model;
    fm.name = o.name;
    fm.neutral = ctx.in(kMesh)->mesh;
    const Eigen::Index rows = 3 * Eigen::Index(fm.n_vertices());
    fm.identity_modes.resize(rows, 0);
    fm.expression_deltas.resize(rows, 0);
    const std::string file = o.landmarks_file;
    if (!file.empty() && !o.landmarks.empty())
      throw std::invalid_argument("params 'landmarks' and 'landmarks_file' are both given: give one");
    const auto marks = file.empty() ? o.landmarks : read_landmark_file(file);
    const std::string from = file.empty() ? "param 'landmarks'" : file;
    if (!marks.empty() && marks.size() != 68)
      throw std::invalid_argument(fmt::format("{} has {} entries; the iBUG order has 68", from, marks.size()));
    // File index -> mesh index, where the loader dropped vertices.
    std::map<long, int> of_file;
    long file_vertices = long(fm.n_vertices());
    if (ctx.has(kSourceVertex)) {
      const Eigen::VectorXd& src = ctx.in(kSourceVertex)->value;
      if (src.size() != Eigen::Index(fm.n_vertices()))
        throw std::invalid_argument(fmt::format("input 'source_vertex' has {} entries for a mesh of {} vertices", src.size(),
                                                fm.n_vertices()));
      for (Eigen::Index v = 0; v < src.size(); ++v) of_file[long(src[v])] = int(v), file_vertices = std::max(file_vertices, long(src[v]) + 1);
    }
    for (size_t k = 0; k < marks.size(); ++k) {
      if (marks[k] != std::floor(marks[k]) || marks[k] < -1 || marks[k] >= double(file_vertices))
        throw std::invalid_argument(fmt::format("{}[{}] is {}: not -1 or a vertex index below {}", from, k, marks[k],
                                                file_vertices));
      int mark = int(marks[k]);
      if (mark >= 0 && !of_file.empty()) {
        auto it = of_file.find(mark);
        if (it == of_file.end())
          throw std::invalid_argument(fmt::format("{}[{}] is file vertex {}, which no triangle uses (mesh.load "
                                                  "dropped it): pick a vertex on the surface",
                                                  from, k, mark));
        mark = it->second;
      }
      fm.landmarks.push_back(mark);
    }
    fm.check();
    ctx.out(kModel, std::move(v));
  }
};
FURROW_NODE(FaceFromMeshNode);

namespace {

struct IctFaceOptions {
  std::string folder = std::string();
  int64_t identities = 100;
  std::vector<std::string> expressions = {};
  int64_t face_region_vertices = 9409;
};

const ParamBinding<IctFaceOptions>& ict_face_params() {
  static const auto b =
      ParamBinding<IctFaceOptions>()
          .required_path("folder", &IctFaceOptions::folder, "the FaceXModel folder (with vertex_indices.json)")
          .add("identities", &IctFaceOptions::identities, "identity modes to read (identity000.obj ...)", 0, 100)
          .add("expressions", &IctFaceOptions::expressions, "expression shapes to read (empty: all listed in vertex_indices.json)")
          .add("face_region_vertices", &IctFaceOptions::face_region_vertices, "keep the first N vertices (the face region); 0 keeps all", 0,
               1e8);
  return b;
}

}  // namespace

class IctFaceNode final : public Node {
  static constexpr Out<FaceModelValue> kModel{"model"};

 public:
  static NodeSpec describe() {
    return ict_face_params().declare(
        NodeSpec("face.ict", "1",
                 "ICT-FaceKit's FaceXModel folder (full upstream OBJs or the face-region cuts) as a face model: "
                 "identity modes, expression deltas and the 68 landmarks of vertex_indices.json, in cm.")
            .output(kModel, "the face model"));
  }
  void compute(ComputeContext& ctx) const override {
    const IctFaceOptions opts = ict_face_params().read(ctx.params());
    IctOptions o;
    o.identities = int(opts.identities);
    o.expressions = opts.expressions;
    o.face_region_vertices = size_t(opts.face_region_vertices);
    const fs::path folder = opts.folder;
    // Users point Furrow at their own copy (it is not bundled): say where to
    // get it and how to give it, on the graph that was run.
    if (!has_ict_facekit(folder))
      throw std::invalid_argument(fmt::format(
          "no ICT-FaceKit FaceXModel folder at '{}' (no vertex_indices.json there): get it from {} and give it "
          "(the graphs that read it: --set ict_folder=/path/to/FaceXModel; this node: {}); where it is only the "
          "face that landmarks are found with (the transfer graphs' landmark_reference=ict), --set "
          "landmark_reference=donor finds them with the procedural face instead (rough on a real face: then give "
          "5, clicked on the page `furrow pick MESH` writes)",
          folder.string(), kWhereIctFaceKitIs, ctx.set_advice("folder", "/path/to/FaceXModel")));
    auto v = std::make_shared<FaceModelValue>(load_ict_facekit(folder, o));
    ctx.log().info(v->summary());
    ctx.out(kModel, std::move(v));
  }
};
FURROW_NODE(IctFaceNode);

namespace {

struct LandmarkReferenceOptions {
  std::string ict_folder = std::string("");
  int64_t rows = 108;
};

const ParamBinding<LandmarkReferenceOptions>& landmark_reference_params() {
  static const auto b = ParamBinding<LandmarkReferenceOptions>()
                            .path("ict_folder", &LandmarkReferenceOptions::ict_folder,
                                  "ICT-FaceKit's FaceXModel folder (with vertex_indices.json), or '' for none")
                            .add("rows", &LandmarkReferenceOptions::rows, "the procedural face's grid rows, where it is the one", 24, 2000);
  return b;
}

}  // namespace

// The face a mesh's landmarks are found with where the user did not say:
// ICT-FaceKit's real face where its folder is there (landmarks on a real
// scan about 0.1 cm off against the procedural face's 1 cm), else the
// embedded procedural one, so the one-command route works with or without
// the user's copy of ICT-FaceKit.
class LandmarkReferenceNode final : public Node {
  static constexpr Out<FaceModelValue> kModel{"model"};

 public:
  static NodeSpec describe() {
    return landmark_reference_params().declare(
        NodeSpec("face.landmark_reference", "1",
                 "The reference face.complete_landmarks finds a mesh's landmarks with, chosen by what is there: "
                 "ICT-FaceKit's mean face (every expression, no identity mode) where `ict_folder` holds its "
                 "FaceXModel, else the procedural face (embedded; rough on real faces). The transfer graphs' "
                 "landmark_reference=auto.")
            .output(kModel, "the reference"));
  }
  void compute(ComputeContext& ctx) const override {
    const LandmarkReferenceOptions opts = landmark_reference_params().read(ctx.params());
    const fs::path folder = opts.ict_folder;
    std::shared_ptr<FaceModelValue> v;
    if (!folder.empty() && has_ict_facekit(folder)) {
      IctOptions o;
      o.identities = 0;
      v = std::make_shared<FaceModelValue>(load_ict_facekit(folder, o));
      ctx.log().info(fmt::format("landmarks are found with ICT-FaceKit's face ({})", folder.string()));
    } else {
      ProceduralFaceOptions o;
      o.rows = int(opts.rows);
      v = std::make_shared<FaceModelValue>(make_procedural_face(o));
      ctx.log().info(fmt::format(
          "landmarks are found with the procedural face: no ICT-FaceKit at '{}' (a real face's come out about 1 cm off "
          "with it; get ICT-FaceKit from {} and --set ict_folder=/path/to/FaceXModel)",
          folder.string(), kWhereIctFaceKitIs));
    }
    ctx.out(kModel, std::move(v));
  }
};
FURROW_NODE(LandmarkReferenceNode);

// Which way a face looks: the frame render.mesh takes as `facing`, so
// pictures of a mesh in another axis convention show its face.
class FaceFacingNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr Out<Matrix> kFacing{"facing"};

 public:
  static NodeSpec describe() {
    return NodeSpec("face.facing", "1",
                    "Which way a face looks, from its landmarks (the outer eye corners and the mouth): a 3x3 rotation "
                    "whose columns are the face's right, up and front in the mesh's coordinates, snapped to the mesh's "
                    "axes (base/geometry/face_facing.h): identity for a y-up face looking along +z, and where the landmarks are "
                    "missing. Give it to render.mesh's `facing` so a mesh written z-up is pictured from its front, upright.")
        .input(kModel, "the face with its landmarks (face.complete_landmarks')")
        .output(kFacing, "the face's frame: columns right, up, front");
  }
  void compute(ComputeContext& ctx) const override {
    const FaceModel& m = ctx.in(kModel)->model;
    const Eigen::Matrix3d f = face_facing(positions_of(m.neutral), m.landmarks);
    if (!f.isIdentity())
      ctx.log().info(fmt::format("the face looks along ({:g}, {:g}, {:g}), its up ({:g}, {:g}, {:g}): pictured so", f(0, 2), f(1, 2),
                                 f(2, 2), f(0, 1), f(1, 1), f(2, 1)));
    ctx.out(kFacing, std::make_shared<Matrix>(Eigen::MatrixXd(f)));
  }
};
FURROW_NODE(FaceFacingNode);

namespace {

// face.facewarehouse's params: paths under the FaceWarehouse root (the loader takes them whole).
struct FaceWarehouseParams {
  std::string root = std::string();
  std::vector<std::string> testers = {"Tester_1"};
  std::string topology = "Tester_1/TrainingPose/pose_0.obj";
  std::vector<double> landmarks = {};
};

const ParamBinding<FaceWarehouseParams>& face_warehouse_params() {
  static const auto b =
      ParamBinding<FaceWarehouseParams>()
          .required_path("root", &FaceWarehouseParams::root, "the FaceWarehouse folder holding the Tester_k folders", false)
          .add("testers", &FaceWarehouseParams::testers, "tester folders under root")
          .add("topology", &FaceWarehouseParams::topology, "an OBJ under root giving faces and UVs")
          .add("landmarks", &FaceWarehouseParams::landmarks, "marker vertex indices (optional)");
  return b;
}

}  // namespace

class FaceWarehouseNode final : public Node {
  static constexpr Out<FaceModelValue> kModel{"model"};

 public:
  static NodeSpec describe() {
    return face_warehouse_params().declare(
        NodeSpec("face.facewarehouse", "2",
                 "FaceWarehouse per-tester blendshapes (Tester_k/Blendshape/shape.bs) as a face model; identity "
                 "modes are the testers' neutrals minus the first's, expressions their mean deltas.")
            .output(kModel, "the face model"));
  }
  // The result depends on the files compute reads, not on the whole root:
  // FaceWarehouse holds every tester's 20 training poses and more (GBs),
  // which a key over the folder would read at every plan and which an
  // unrelated edit there would invalidate.
  void hash(const Params& p, Hasher& h) const override {
    const FaceWarehouseParams o = face_warehouse_params().read(p);
    const std::filesystem::path root = o.root;
    for (auto& t : o.testers) hash_file_or_absence(h, root / t / "Blendshape" / "shape.bs");
    hash_file_or_absence(h, root / o.topology);
  }
  void compute(ComputeContext& ctx) const override {
    const FaceWarehouseParams opts = face_warehouse_params().read(ctx.params());
    const std::filesystem::path root = opts.root;
    FaceWarehouseOptions o;
    for (auto& t : opts.testers) o.testers.push_back(root / t);
    o.topology_obj = root / opts.topology;
    for (double l : opts.landmarks) o.landmarks.push_back(int(l));
    auto v = std::make_shared<FaceModelValue>(load_facewarehouse(o));
    ctx.log().info(v->summary());
    ctx.out(kModel, std::move(v));
  }
};
FURROW_NODE(FaceWarehouseNode);

namespace {

struct SubjectsOptions {
  int64_t count = 8;
  double spread = 1.0;
  double age_min = 20;
  double age_max = 70;
  int64_t seed = 1;
};

const ParamBinding<SubjectsOptions>& subjects_params() {
  static const auto b = ParamBinding<SubjectsOptions>()
                            .add("count", &SubjectsOptions::count, "number of subjects", 1, 1e6)
                            .add("spread", &SubjectsOptions::spread, "multiplier of the model's identity spread", 0, 10)
                            .add("age_min", &SubjectsOptions::age_min, "youngest age drawn (years)", 10, 95)
                            .add("age_max", &SubjectsOptions::age_max, "oldest age drawn (years)", 10, 95)
                            .add("seed", &SubjectsOptions::seed, "random seed", 0, 1e15);
  return b;
}

}  // namespace

class SubjectsNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr Out<Matrix> kIdentities{"identities"};
  static constexpr Out<Vector> kAges{"ages"};

 public:
  static NodeSpec describe() {
    return subjects_params().declare(
        NodeSpec("face.subjects", "2",
                 "Random subjects: identity weight vectors drawn from N(0, (spread·σ)²) per mode, σ the model's "
                 "plausible spread; one row per subject; and their ages, uniform between age_min and age_max. "
                 "Deterministic for a seed (the identities do not depend on the ages' range).")
            .input(kModel, "the face model")
            .output(kIdentities, "subjects × identity modes")
            .output(kAges, "each subject's age in years"));
  }
  void compute(ComputeContext& ctx) const override {
    const SubjectsOptions o = subjects_params().read(ctx.params());
    auto m = ctx.in(kModel);
    const int n = int(o.count), k = m->model.n_identity_modes();
    const double age_min = o.age_min, age_max = o.age_max;
    if (age_max < age_min) throw std::runtime_error(fmt::format("param 'age_max' ({}) is below 'age_min' ({})", age_max, age_min));
    const uint64_t seed = uint64_t(o.seed);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> normal(0.0, m->model.identity_sigma * o.spread);
    Eigen::MatrixXd w(n, k);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < k; ++j) w(i, j) = normal(rng);
    // Ages from a stream of their own, so that the identities of a seed stay
    // those they were before subjects had ages.
    std::mt19937_64 age_rng(seed ^ 0xa9e5u);
    std::uniform_real_distribution<double> uniform(0.0, 1.0);
    Eigen::VectorXd ages(n);
    for (int i = 0; i < n; ++i) ages[i] = age_min + (age_max - age_min) * uniform(age_rng);
    ctx.out(kIdentities, std::make_shared<Matrix>(std::move(w)));
    ctx.out(kAges, std::make_shared<Vector>(std::move(ages)));
  }
};
FURROW_NODE(SubjectsNode);

namespace {

struct FaceInstanceOptions {
  std::vector<double> identity = {};
  std::vector<std::string> expressions = {};
  bool retarget = true;
};

const ParamBinding<FaceInstanceOptions>& face_instance_params() {
  static const auto b =
      ParamBinding<FaceInstanceOptions>()
          .add("identity", &FaceInstanceOptions::identity, "identity weights when the identity input is unconnected (missing ones are 0)")
          .add("expressions", &FaceInstanceOptions::expressions,
               "expression weights as name=weight when the expression input is unconnected")
          .add("retarget", &FaceInstanceOptions::retarget, "scale expression deltas by the subject's local size");
  return b;
}

}  // namespace

class FaceInstanceNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr Out<Mesh> kMesh{"mesh"};

 public:
  static NodeSpec describe() {
    return face_instance_params().declare(
        NodeSpec("face.instance", "1", "One face of a model: a subject (identity weights) performing an expression, as a mesh with UVs.")
            .input(kModel, "the face model")
            .input(kIdentityWeights, "identity weights (default: the identity param)")
            .input(kExpressionWeights, "expression weights (default: the expressions param)")
            .output(kMesh, "the face"));
  }
  void compute(ComputeContext& ctx) const override {
    const FaceInstanceOptions o = face_instance_params().read(ctx.params());
    auto m = ctx.in(kModel);
    Eigen::VectorXd w_id, w_exp;
    subject_and_expression(ctx, m->model, o.identity, o.expressions, w_id, w_exp);
    auto out = std::make_shared<Mesh>();
    out->mesh = mesh_with_positions(m->model.neutral, expression_face(m->model, w_id, w_exp, o.retarget));
    ctx.out(kMesh, std::move(out));
  }
};
FURROW_NODE(FaceInstanceNode);

}  // namespace furrow

namespace furrow {

namespace {

struct ExpressionSetOptions {
  std::vector<std::string> expressions = {};
};

const ParamBinding<ExpressionSetOptions>& expression_set_params() {
  static const auto b = ParamBinding<ExpressionSetOptions>().add("expressions", &ExpressionSetOptions::expressions, "one entry per frame");
  return b;
}

}  // namespace

class ExpressionSetNode final : public Node {
  static constexpr In<FaceModelValue> kModel{"model"};
  static constexpr Out<Seq<Vector>> kExpressions{"expressions"};

 public:
  static NodeSpec describe() {
    return expression_set_params().declare(
        NodeSpec("face.expression_set", "1",
                 "A sequence of expression weight vectors, one per entry of `expressions`; an entry lists "
                 "name=weight pairs separated by '+' (e.g. 'browInnerUp_L=1+browInnerUp_R=1'; 'neutral' for none). Feed it to a "
                 "foreach over face.wrinkles or face.instance.")
            .input(kModel, "the face model (names are checked against it)")
            .output(kExpressions, "the weight vectors"));
  }
  void compute(ComputeContext& ctx) const override {
    const ExpressionSetOptions o = expression_set_params().read(ctx.params());
    const FaceModel& fm = ctx.in(kModel)->model;
    std::vector<ValuePtr> items;
    for (const std::string& entry : o.expressions) items.push_back(std::make_shared<Vector>(expression_from_entry(fm, entry)));
    ctx.out(kExpressions, std::make_shared<Sequence>("vector", std::move(items)));
  }
};
FURROW_NODE(ExpressionSetNode);

}  // namespace furrow
