#include "nodes/stages/mesh_io/gltf_writer.h"

#include <fmt/format.h>

#include <cstring>
#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <tuple>

#include "base/geometry/vertex_normals.h"
#include "nodes/stages/mesh_io/glb_container.h"
#include "nodes/stages/mesh_io/meshopt_gltf.h"

namespace furrow {

namespace {

using json = nlohmann::json;
constexpr int kFloat = 5126, kUInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;

// The buffers being assembled: the plain layout (what the views describe),
// and with meshopt the compressed bytes in the BIN chunk beside an empty
// fallback buffer of the plain layout's size.
struct Assembly {
  json j;
  std::string plain, packed;
  bool meshopt = false;

  // A view of `count` elements of `stride` bytes; `mode` ATTRIBUTES or TRIANGLES.
  int view(const void* data, size_t count, size_t stride, int target, const char* mode, size_t vertex_count = 0) {
    while (plain.size() % 4) plain.push_back('\0');
    json v = {{"buffer", meshopt ? 1 : 0}, {"byteOffset", plain.size()}, {"byteLength", count * stride}};
    if (target) v["target"] = target;
    if (target == kArrayBuffer) v["byteStride"] = stride;
    if (meshopt) {
      const std::string enc = std::string(mode) == "TRIANGLES"
                                  ? encode_meshopt_triangles(static_cast<const unsigned*>(data), count, vertex_count)
                                  : encode_meshopt_attributes(data, count, stride);
      while (packed.size() % 4) packed.push_back('\0');
      v["extensions"]["EXT_meshopt_compression"] = {{"buffer", 0}, {"byteOffset", packed.size()}, {"byteLength", enc.size()},
                                                    {"byteStride", stride}, {"count", count}, {"mode", mode}};
      packed += enc;
    }
    plain.append(static_cast<const char*>(data), count * stride);
    j["bufferViews"].push_back(v);
    return int(j["bufferViews"].size()) - 1;
  }

  int accessor(int view, size_t count, const char* type, int component, const std::vector<float>* min = nullptr,
               const std::vector<float>* max = nullptr) {
    json a = {{"bufferView", view}, {"componentType", component}, {"count", count}, {"type", type}};
    if (min) a["min"] = *min, a["max"] = *max;
    j["accessors"].push_back(a);
    return int(j["accessors"].size()) - 1;
  }

  int vec3(const std::vector<float>& xyz, int target) {
    const size_t n = xyz.size() / 3;
    std::vector<float> lo(3, 0), hi(3, 0);
    for (size_t i = 0; i < n; ++i)
      for (size_t c = 0; c < 3; ++c) {
        lo[c] = i ? std::min(lo[c], xyz[3 * i + c]) : xyz[c];
        hi[c] = i ? std::max(hi[c], xyz[3 * i + c]) : xyz[c];
      }
    return accessor(view(xyz.data(), n, 12, target, "ATTRIBUTES"), n, "VEC3", kFloat, &lo, &hi);
  }
};

}  // namespace

namespace {

void check_morph_mesh(const GltfMorphMesh& m) {
  const Eigen::Index nv = m.V.rows(), nf = m.F.rows();
  if (m.morph_deltas.size() != m.morph_names.size()) throw std::invalid_argument("write_glb: a name per morph target");
  for (const auto& d : m.morph_deltas)
    if (d.rows() != nv) throw std::invalid_argument("write_glb: a morph target of another vertex count");
  if (m.corner_uv.size() && (m.corner_uv.rows() != nf || m.corner_uv.cols() != 6)) throw std::invalid_argument("write_glb: corner_uv is F × 6");
  if (!m.clip_times.empty() && (m.clip_weights.rows() != Eigen::Index(m.clip_times.size()) ||
                                m.clip_weights.cols() != Eigen::Index(m.morph_names.size())))
    throw std::invalid_argument("write_glb: clip_weights is clip_times × morph targets");
  if (nf == 0 || m.F.minCoeff() < 0 || m.F.maxCoeff() >= nv) throw std::invalid_argument("write_glb: triangles index past the vertices");
}

// glTF vertices: one per (position, uv) pair. Vertex v's first pair is glTF
// vertex v, the seam's other copies follow the mesh's vertices, so a reader
// that welds them (read_gltf) gives the mesh's own vertex order back:
// landmark lists and per-frame OBJs keep their indices.
struct GltfVertices {
  std::vector<Eigen::Index> source;  // glTF vertex -> mesh vertex
  std::vector<float> uv;             // 2 per glTF vertex
  std::vector<unsigned> index;       // 3 per triangle

  explicit GltfVertices(const GltfMorphMesh& m) {
    const Eigen::Index nv = m.V.rows(), nf = m.F.rows();
    source.resize(size_t(nv));
    for (Eigen::Index v = 0; v < nv; ++v) source[size_t(v)] = v;
    uv.assign(size_t(nv) * 2, 0.0f);
    index.resize(size_t(nf) * 3);
    std::vector<bool> placed(size_t(nv), false);
    std::map<std::tuple<Eigen::Index, double, double>, unsigned> vertex_of;
    for (Eigen::Index f = 0; f < nf; ++f)
      for (int c = 0; c < 3; ++c) {
        const Eigen::Index v = m.F(f, c);
        const double u = m.corner_uv.size() ? m.corner_uv(f, 2 * c) : 0, w = m.corner_uv.size() ? m.corner_uv(f, 2 * c + 1) : 0;
        const unsigned next = placed[size_t(v)] ? unsigned(source.size()) : unsigned(v);
        auto [it, fresh] = vertex_of.try_emplace({v, u, w}, next);
        if (fresh) {
          if (placed[size_t(v)]) source.push_back(v), uv.push_back(0.0f), uv.push_back(0.0f);
          placed[size_t(v)] = true;
          uv[2 * size_t(it->second)] = float(u), uv[2 * size_t(it->second) + 1] = float(1.0 - w);  // glTF's v runs down the image
        }
        index[size_t(f * 3 + c)] = it->second;
      }
  }
  // Rows of X (one per mesh vertex) per glTF vertex, as floats.
  std::vector<float> gather(const Eigen::MatrixX3d& X) const {
    std::vector<float> out(3 * source.size());
    for (size_t i = 0; i < source.size(); ++i)
      for (int c = 0; c < 3; ++c) out[3 * i + size_t(c)] = float(X(source[i], c));
    return out;
  }
};

// The one primitive: positions, normals, UVs, triangles, morph targets.
json primitive_of(const GltfMorphMesh& m, const GltfWriteOptions& options, GltfVertices& gv, Assembly& a) {
  const size_t n = gv.source.size();
  json prim = {{"mode", 4}, {"attributes", json::object()}};
  prim["attributes"]["POSITION"] = a.vec3(gv.gather(m.V), kArrayBuffer);
  Eigen::MatrixX3d base_normals;
  if (options.normals) {
    base_normals = vertex_normals(m.F, m.V);
    prim["attributes"]["NORMAL"] = a.vec3(gv.gather(base_normals), kArrayBuffer);
  }
  if (m.corner_uv.size())
    prim["attributes"]["TEXCOORD_0"] = a.accessor(a.view(gv.uv.data(), n, 8, kArrayBuffer, "ATTRIBUTES"), n, "VEC2", kFloat);
  prim["indices"] =
      a.accessor(a.view(gv.index.data(), gv.index.size(), 4, kElementArrayBuffer, "TRIANGLES", n), gv.index.size(), "SCALAR", kUInt);
  for (size_t k = 0; k < m.morph_deltas.size(); ++k) {
    json t = {{"POSITION", a.vec3(gv.gather(m.morph_deltas[k]), kArrayBuffer)}};
    if (options.normals) t["NORMAL"] = a.vec3(gv.gather(vertex_normals(m.F, m.V + m.morph_deltas[k]) - base_normals), kArrayBuffer);
    prim["targets"].push_back(t);
  }
  return prim;
}

// The clip: each keyframe's morph weights, linear between.
void add_clip(const GltfMorphMesh& m, Assembly& a) {
  std::vector<float> times(m.clip_times.begin(), m.clip_times.end()), weights;
  for (Eigen::Index f = 0; f < m.clip_weights.rows(); ++f)
    for (Eigen::Index k = 0; k < m.clip_weights.cols(); ++k) weights.push_back(float(m.clip_weights(f, k)));
  std::vector<float> lo{times.front()}, hi{times.back()};
  const int in = a.accessor(a.view(times.data(), times.size(), 4, 0, "ATTRIBUTES"), times.size(), "SCALAR", kFloat, &lo, &hi);
  const int out = a.accessor(a.view(weights.data(), weights.size(), 4, 0, "ATTRIBUTES"), weights.size(), "SCALAR", kFloat);
  a.j["animations"] = {{{"name", m.clip_name},
                        {"samplers", {{{"input", in}, {"output", out}, {"interpolation", "LINEAR"}}}},
                        {"channels", {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "weights"}}}}}}}};
}

// The buffers (meshopt: the packed one, with the plain one as its fallback) and the container.
std::string container_of(Assembly& a, bool meshopt) {
  GlbParts glb;
  while (a.plain.size() % 4) a.plain.push_back('\0');
  if (meshopt) {
    a.j["buffers"] = {{{"byteLength", a.packed.size()}},
                      {{"byteLength", a.plain.size()}, {"extensions", {{"EXT_meshopt_fallback", {{"fallback", true}}}}}}};
    a.j["extensionsUsed"] = {"EXT_meshopt_compression"};
    a.j["extensionsRequired"] = {"EXT_meshopt_compression"};
    glb.bin = a.packed;
  } else {
    a.j["buffers"] = {{{"byteLength", a.plain.size()}}};
    glb.bin = a.plain;
  }
  glb.json = a.j.dump();
  return join_glb(glb);
}

}  // namespace

std::string write_glb(const GltfMorphMesh& m, const GltfWriteOptions& options) {
  check_morph_mesh(m);
  GltfVertices gv(m);
  Assembly a;
  a.meshopt = options.meshopt;
  a.j = {{"asset", {{"version", "2.0"}, {"generator", "Furrow"}}}, {"scene", 0}, {"scenes", {{{"nodes", {0}}}}},
         {"bufferViews", json::array()}, {"accessors", json::array()}};
  json mesh = {{"name", m.mesh_name}, {"primitives", {primitive_of(m, options, gv, a)}}};
  if (!m.morph_names.empty()) {
    mesh["extras"]["targetNames"] = m.morph_names;
    mesh["weights"] = std::vector<double>(m.morph_names.size(), 0.0);
  }
  a.j["meshes"] = {mesh};
  a.j["nodes"] = {{{"name", m.mesh_name}, {"mesh", 0}}};
  if (!m.clip_times.empty() && !m.morph_names.empty()) add_clip(m, a);
  return container_of(a, options.meshopt);
}

GltfMorphMesh morph_mesh_of_frames(const Eigen::MatrixX3i& F, const std::vector<Eigen::MatrixX3d>& frames,
                                   const std::vector<double>& times, const Eigen::MatrixXd& corner_uv) {
  if (frames.empty() || frames.size() != times.size()) throw std::invalid_argument("morph_mesh_of_frames: a time per frame, at least one frame");
  GltfMorphMesh m;
  m.F = F;
  m.V = frames[0];
  m.corner_uv = corner_uv;
  for (size_t k = 1; k < frames.size(); ++k) {
    if (frames[k].rows() != m.V.rows()) throw std::invalid_argument(fmt::format("morph_mesh_of_frames: frame {} has another vertex count", k));
    m.morph_names.push_back(fmt::format("frame_{}", k));
    m.morph_deltas.push_back(frames[k] - frames[0]);
  }
  if (frames.size() > 1) {
    m.clip_times = times;
    m.clip_weights = Eigen::MatrixXd::Zero(Eigen::Index(times.size()), Eigen::Index(frames.size() - 1));
    for (size_t k = 1; k < frames.size(); ++k) m.clip_weights(Eigen::Index(k), Eigen::Index(k - 1)) = 1;
  }
  return m;
}

}  // namespace furrow
