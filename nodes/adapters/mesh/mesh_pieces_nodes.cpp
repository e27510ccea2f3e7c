// mesh.split_pieces and mesh.carry_pieces: a mesh made of pieces (the skin,
// and eyeballs, teeth, a mouth interior, lashes beside it) as its face piece,
// which every stage works on, and the rest, carried rigidly with the face
// part nearest to each piece in every frame (base/geometry/mesh_pieces.h,
// base/geometry/piece_motion.h).
#include <algorithm>
#include <fmt/format.h>
#include <map>
#include <numeric>

#include "base/geometry/mesh_arrays.h"
#include "base/geometry/mesh_pieces.h"
#include "base/geometry/piece_motion.h"
#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/metrics.h"
#include "nodes/stages/face_model/landmark_file.h"
#include "nodes/stages/registration/complete_landmarks.h"
#include "nodes/values/face_model_value.h"
#include "nodes/values/mesh.h"

namespace furrow {

namespace {

// A Mesh value on some of `whole`'s vertices (ascending), with its UVs and
// per-vertex properties.
std::shared_ptr<Mesh> part_of(const Mesh& whole, const std::vector<int>& vertices) {
  const MeshPart part = mesh_part(triangles_of(whole.mesh), positions_of(whole.mesh),
                                  whole.has_uvs() ? corner_uvs_of(whole.mesh) : Eigen::MatrixXd(), vertices);
  auto out = std::make_shared<Mesh>();
  if (part.V.rows() == 0) return out;
  out->mesh = mesh_from_arrays(part.F, part.V, part.corner_uv);
  for (const auto& [name, h] : whole.scalar_props) {
    auto to = out->add_scalar_property(name);
    for (size_t i = 0; i < part.source.size(); ++i)
      out->mesh.property(to, TriMesh::VertexHandle(int(i))) = whole.mesh.property(h, TriMesh::VertexHandle(part.source[i]));
  }
  for (const auto& [name, h] : whole.vector_props) {
    auto to = out->add_vector_property(name);
    for (size_t i = 0; i < part.source.size(); ++i)
      out->mesh.property(to, TriMesh::VertexHandle(int(i))) = whole.mesh.property(h, TriMesh::VertexHandle(part.source[i]));
  }
  return out;
}

// The given landmarks (file indices, -1 for none) as vertices of the mesh.
std::vector<int> landmark_vertices(const std::vector<double>& given, const std::string& file, const Eigen::VectorXd* source_vertex,
                                   size_t nv) {
  const std::vector<double> marks = file.empty() ? given : read_landmark_file(file);
  std::map<long, int> of_file;
  if (source_vertex)
    for (Eigen::Index v = 0; v < source_vertex->size(); ++v) of_file[long((*source_vertex)[v])] = int(v);
  std::vector<int> out;
  for (double m : marks) {
    if (m < 0) continue;
    if (!source_vertex) {
      if (m < double(nv)) out.push_back(int(m));
    } else if (auto it = of_file.find(long(m)); it != of_file.end()) {
      out.push_back(it->second);
    }
  }
  return out;
}

}  // namespace

namespace {

struct SplitPiecesOptions {
  std::vector<double> landmarks = {};
  std::string landmarks_file = std::string();
};

const ParamBinding<SplitPiecesOptions>& split_pieces_params() {
  static const auto b =
      ParamBinding<SplitPiecesOptions>()
          .add("landmarks", &SplitPiecesOptions::landmarks,
               "the landmarks given (68 vertex indices of the file, -1 for none), to choose the face by")
          .path("landmarks_file", &SplitPiecesOptions::landmarks_file, "the same from a file (face.from_mesh's landmarks_file)");
  return b;
}

}  // namespace

class SplitPiecesNode final : public Node {
  static constexpr In<Mesh> kMesh{"mesh"};
  static constexpr OptionalIn<FaceModelValue> kReference{"reference"};
  static constexpr OptionalIn<Vector> kSourceVertex{"source_vertex"};
  static constexpr Out<Mesh> kFace{"face"};
  static constexpr Out<Vector> kSourceVertexOut{"source_vertex"};
  static constexpr Out<Mesh> kPieces{"pieces"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return split_pieces_params().declare(
        NodeSpec("mesh.split_pieces", "2",
                 "A mesh's connected pieces: the face piece, which the stages work on, and the rest (eyeballs, "
                 "teeth, a mouth interior, lashes: a registration has nothing to hold them by), reported with their "
                 "sizes. The face piece is the one with the most given landmarks; with none given, of the pieces at "
                 "least a tenth of the largest's area, the one the reference face fits best (the markerless search's "
                 "inner fit: a head beside a larger body), else the largest. mesh.carry_pieces puts the rest back on "
                 "each frame.")
            .input(kMesh, "the mesh, any number of pieces")
            .input(kReference, "the face the landmarks are found with, to tell the face piece by its fit")
            .input(kSourceVertex, "each vertex's index in the file (mesh.load's), for the landmarks")
            .output(kFace, "the face piece")
            .output(kSourceVertexOut, "each face vertex's index in the file (or in the input mesh)")
            .output(kPieces, "every other piece, as one mesh (empty where there are none)")
            .output(kMetrics,
                    "pieces (besides the face), pieces_vertices, pieces_area_share (their area over the face's), "
                    "face_vertices, face_landmarks (given landmarks on the face piece), landmarks_elsewhere"));
  }
  void compute(ComputeContext& ctx) const override {
    auto in = ctx.in(kMesh);
    const Eigen::MatrixX3i F = triangles_of(in->mesh);
    const Eigen::MatrixX3d V = positions_of(in->mesh);
    const MeshPieces pieces = mesh_pieces(F, V);
    auto src = ctx.has(kSourceVertex) ? ctx.in(kSourceVertex) : nullptr;
    if (src && src->value.size() != V.rows())
      throw std::invalid_argument(fmt::format("input 'source_vertex' has {} entries for a mesh of {} vertices", src->value.size(), V.rows()));
    const SplitPiecesOptions o = split_pieces_params().read(ctx.params());
    const std::vector<int> marks = landmark_vertices(o.landmarks, o.landmarks_file, src ? &src->value : nullptr, size_t(V.rows()));
    std::vector<int> marks_on(pieces.vertices.size(), 0);
    for (int v : marks) ++marks_on[size_t(pieces.piece_of[size_t(v)])];
    // Most landmarks, then the largest area.
    std::vector<size_t> order(pieces.vertices.size());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return marks_on[a] != marks_on[b] ? marks_on[a] > marks_on[b] : pieces.area[a] > pieces.area[b];
    });
    size_t face = order.front();
    std::string chosen_by = marks.empty() ? "the largest" : fmt::format("with {} of the {} landmarks given", marks_on[face], marks.size());
    // No landmarks: the large pieces judged by how the reference fits each.
    if (marks.empty() && ctx.has(kReference)) {
      const FaceModel& ref = ctx.in(kReference)->model;
      std::vector<size_t> large;
      for (size_t k : order)
        if (pieces.triangles[k] > 0 && pieces.area[k] >= 0.1 * pieces.area[order.front()]) large.push_back(k);
      if (large.size() > 1) {  // one large piece: nothing to judge
        const UnmarkedAlignmentOptions search = inner_face_search(ref.landmarks);
        double best = -1;
        for (size_t k : large) {
          const MeshPart part = mesh_part(F, V, Eigen::MatrixXd(), pieces.vertices[k]);
          const UnmarkedAlignment a = align_unmarked(triangles_of(ref.neutral), positions_of(ref.neutral), part.F, part.V, search);
          ctx.log().info(fmt::format("piece of {} vertices: the reference fits it {:.2f} (inner face)", pieces.vertices[k].size(), a.inner_fit));
          if (a.inner_fit > best) best = a.inner_fit, face = k;
        }
        chosen_by = fmt::format("the reference fits it best: {:.2f}", best);
      }
    }
    std::vector<int> rest;
    for (size_t k = 0; k < pieces.vertices.size(); ++k)
      if (k != face && pieces.triangles[k] > 0) rest.insert(rest.end(), pieces.vertices[k].begin(), pieces.vertices[k].end());
    std::sort(rest.begin(), rest.end());
    auto face_mesh = part_of(*in, pieces.vertices[face]);
    auto rest_mesh = part_of(*in, rest);
    Eigen::VectorXd face_source(Eigen::Index(pieces.vertices[face].size()));
    for (size_t i = 0; i < pieces.vertices[face].size(); ++i) {
      const int v = pieces.vertices[face][i];
      face_source[Eigen::Index(i)] = src ? src->value[v] : double(v);
    }
    // The report: each other piece with its size against the face's.
    const double face_area = std::max(pieces.area[face], 1e-300);
    std::vector<std::string> sizes;
    int others = 0;
    double other_area = 0;
    for (size_t k : order) {
      if (k == face || pieces.triangles[k] == 0) continue;
      ++others, other_area += pieces.area[k];
      if (sizes.size() < 12)
        sizes.push_back(fmt::format("{} vertices, {:.2g}% of the face's area", pieces.vertices[k].size(), 100 * pieces.area[k] / face_area));
    }
    const int elsewhere = int(marks.size()) - marks_on[face];
    if (others > 0)
      ctx.log().info(fmt::format("the face is a piece of {} vertices ({}); {} other piece{} carried with it: {}{}",
                                 pieces.vertices[face].size(), chosen_by, others, others == 1 ? "" : "s", fmt::join(sizes, "; "),
                                 others > 12 ? "; ..." : ""));
    if (elsewhere > 0)
      ctx.log().warn(fmt::format("{} of the {} landmarks given lie on other pieces than the face's: they are not used",
                                 elsewhere, marks.size()));
    auto m = std::make_shared<Metrics>();
    m->set("pieces", double(others));
    m->set("pieces_vertices", double(rest.size()));
    m->set("pieces_area_share", other_area / face_area);
    m->set("face_vertices", double(pieces.vertices[face].size()));
    m->set("face_landmarks", double(marks_on[face]));
    m->set("landmarks_elsewhere", double(elsewhere));
    ctx.out(kFace, std::move(face_mesh));
    ctx.out(kSourceVertexOut, std::make_shared<Vector>(std::move(face_source)));
    ctx.out(kPieces, std::move(rest_mesh));
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(SplitPiecesNode);

namespace {

struct CarryOption {
  std::string carry = "follow";
};

const ParamBinding<CarryOption>& carry_params() {
  static const auto b =
      ParamBinding<CarryOption>().choice("carry", &CarryOption::carry, {"follow", "stay"},
                                         "follow: each piece moves rigidly with the face part nearest to it; stay: left in place");
  return b;
}

}  // namespace

class CarryPiecesNode final : public Node {
  static constexpr In<Mesh> kRest{"rest"};
  static constexpr In<Mesh> kFrame{"frame"};
  static constexpr In<Mesh> kPieces{"pieces"};
  static constexpr Out<Mesh> kMesh{"mesh"};

 public:
  static NodeSpec describe() {
    return carry_params().declare(
        NodeSpec("mesh.carry_pieces", "2",
                 "A face frame with the pieces mesh.split_pieces took off put back: each piece moved rigidly with "
                 "the face vertices nearest to its own at rest (at least 12: base/geometry/piece_motion.h), "
                 "or left where it was (carry: stay). The pieces' vertices follow the frame's; their scalar "
                 "properties are 0, their vector ones (positions, such as coarse) their own positions. Run it with "
                 "foreach over frames.")
            .input(kRest, "the face at rest, vertex for vertex as the frames (e.g. the subdivided neutral)")
            .input(kFrame, "a face frame")
            .input(kPieces, "the pieces, at rest, in the face's frame (empty: the frame as it is)")
            .output(kMesh, "the frame with the pieces"));
  }
  // Run per frame (foreach over frame): the pieces and their anchors on the
  // rest face are found once for all frames.
  std::unique_ptr<const FrameSetup> setup(ComputeContext& ctx) const override { return prepare(ctx); }

  void compute(ComputeContext& ctx) const override {
    std::unique_ptr<const Prepared> own;
    const Prepared* p = dynamic_cast<const Prepared*>(ctx.frame_setup());
    if (!p) own = prepare(ctx), p = own.get();  // one call for one frame
    auto frame = ctx.in(kFrame);
    if (p->pv.rows() == 0) {
      ctx.out(kMesh, frame);
      return;
    }
    const Eigen::MatrixX3d now = positions_of(frame->mesh);
    if (p->rest.rows() != now.rows())
      throw std::invalid_argument(fmt::format("input 'frame' has {} vertices, 'rest' {}: the frames must be of the rest face",
                                              now.rows(), p->rest.rows()));
    const Eigen::MatrixX3i& pf = p->pf;
    const Eigen::MatrixX3d& pv = p->pv;
    const Eigen::MatrixX3d moved = p->follow ? carry_pieces(p->anchors, p->rest, now, pv) : pv;
    const Eigen::MatrixX3i ff = triangles_of(frame->mesh);
    Eigen::MatrixX3i F(ff.rows() + pf.rows(), 3);
    F << ff, (pf.array() + int(now.rows())).matrix();
    Eigen::MatrixX3d V(now.rows() + moved.rows(), 3);
    V << now, moved;
    Eigen::MatrixXd uv;
    if (frame->has_uvs()) {
      uv = Eigen::MatrixXd::Zero(F.rows(), 6);  // a piece without UVs: its corners at (0, 0)
      uv.topRows(ff.rows()) = corner_uvs_of(frame->mesh);
      if (p->pieces_uv.size()) uv.bottomRows(pf.rows()) = p->pieces_uv;
    }
    auto out = std::make_shared<Mesh>();
    out->mesh = mesh_from_arrays(F, V, uv);
    const int nf = int(now.rows());
    for (const auto& [name, h] : frame->scalar_props) {
      auto to = out->add_scalar_property(name);
      for (Eigen::Index v = 0; v < V.rows(); ++v)
        out->mesh.property(to, TriMesh::VertexHandle(int(v))) = v < nf ? frame->mesh.property(h, TriMesh::VertexHandle(int(v))) : 0.0;
    }
    for (const auto& [name, h] : frame->vector_props) {
      auto to = out->add_vector_property(name);
      for (Eigen::Index v = 0; v < V.rows(); ++v)
        out->mesh.property(to, TriMesh::VertexHandle(int(v))) =
            v < nf ? frame->mesh.property(h, TriMesh::VertexHandle(int(v))) : OpenMesh::Vec3d(V(v, 0), V(v, 1), V(v, 2));
    }
    ctx.out(kMesh, std::move(out));
  }

 private:
  struct Prepared : FrameSetup {
    Eigen::MatrixX3d rest, pv;  // the rest face's and the pieces' positions
    Eigen::MatrixX3i pf;
    Eigen::MatrixXd pieces_uv;  // empty without UVs
    PieceAnchors anchors;
    bool follow = true;
  };
  static std::unique_ptr<const Prepared> prepare(ComputeContext& ctx) {
    auto p = std::make_unique<Prepared>();
    auto pieces = ctx.in(kPieces);
    if (pieces->mesh.n_vertices() == 0) return p;
    p->rest = positions_of(ctx.in(kRest)->mesh);
    p->pf = triangles_of(pieces->mesh);
    p->pv = positions_of(pieces->mesh);
    if (pieces->has_uvs()) p->pieces_uv = corner_uvs_of(pieces->mesh);
    p->follow = carry_params().read(ctx.params()).carry == "follow";
    if (p->follow) p->anchors = anchor_pieces(p->rest, p->pf, p->pv);
    return p;
  }
};
FURROW_NODE(CarryPiecesNode);

}  // namespace furrow
