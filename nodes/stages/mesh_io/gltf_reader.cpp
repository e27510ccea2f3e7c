#include "nodes/stages/mesh_io/gltf_reader.h"

#include <fmt/format.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "nodes/stages/mesh_io/glb_container.h"
#include "nodes/stages/mesh_io/meshopt_gltf.h"

namespace furrow {

namespace {

using Mat4 = Eigen::Matrix4d;

// Textures are not Furrow's business (and KTX2/Basis ones cannot be decoded
// here): every image is accepted undecoded.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) { return true; }

tinygltf::Model load_model(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw MeshReadError(fmt::format("{}: cannot be read", file.string()));
  std::stringstream ss;
  ss << in.rdbuf();
  std::string bytes = ss.str();
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(skip_image, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  const std::string base = file.parent_path().string();
  bool ok = false;
  try {
    if (is_glb(bytes)) {
      // meshopt first: tinygltf rejects its fallback buffers.
      const std::string glb = join_glb(decode_meshopt(split_glb(bytes, file.string()), file.string()));
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, reinterpret_cast<const unsigned char*>(glb.data()), unsigned(glb.size()), base);
    } else {
      if (uses_meshopt(bytes))
        throw MeshReadError(fmt::format("{}: a .gltf with EXT_meshopt_compression; Furrow decodes it in .glb files (gltfpack -i {} -o "
                                        "face.glb writes one)", file.string(), file.filename().string()));
      ok = loader.LoadASCIIFromString(&model, &err, &warn, bytes.data(), unsigned(bytes.size()), base);
    }
  } catch (const MeshReadError&) {
    throw;
  } catch (const std::exception& e) {
    throw MeshReadError(e.what());
  }
  if (!ok) throw MeshReadError(fmt::format("{}: not a readable glTF 2.0 file: {}", file.string(), err.empty() ? warn : err));
  return model;
}

double normalized_component(const unsigned char* p, int type, bool normalized) {
  switch (type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return f; }
    case TINYGLTF_COMPONENT_TYPE_BYTE: { int8_t c; std::memcpy(&c, p, 1); return normalized ? std::max(c / 127.0, -1.0) : c; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: { uint8_t c = *p; return normalized ? c / 255.0 : c; }
    case TINYGLTF_COMPONENT_TYPE_SHORT: { int16_t c; std::memcpy(&c, p, 2); return normalized ? std::max(c / 32767.0, -1.0) : c; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { uint16_t c; std::memcpy(&c, p, 2); return normalized ? c / 65535.0 : c; }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { uint32_t c; std::memcpy(&c, p, 4); return c; }
    default: return std::nan("");
  }
}

struct Reader {
  const tinygltf::Model& model;
  std::string file;

  std::string accessor_name(int a) const { return fmt::format("{}: accessors[{}]", file, a); }

  // count × components values from bufferView `view` at `offset`.
  void read_dense(int view, size_t offset, int component_type, bool normalized, size_t count, size_t components,
                  const std::string& what, std::vector<double>& out, size_t out_stride) const {
    if (view < 0 || size_t(view) >= model.bufferViews.size()) throw MeshReadError(fmt::format("{}: no bufferView {}", what, view));
    const auto& bv = model.bufferViews[size_t(view)];
    if (bv.buffer < 0 || size_t(bv.buffer) >= model.buffers.size()) throw MeshReadError(fmt::format("{}: no buffer {}", what, bv.buffer));
    const auto& data = model.buffers[size_t(bv.buffer)].data;
    const size_t size = size_t(tinygltf::GetComponentSizeInBytes(uint32_t(component_type)));
    if (component_type == TINYGLTF_COMPONENT_TYPE_INT || size == 0 || size > 4)  // normalized_component reads the others
      throw MeshReadError(fmt::format("{}: component type {} is not one glTF allows here", what, component_type));
    const size_t stride = bv.byteStride ? bv.byteStride : size * components;
    const size_t start = bv.byteOffset + offset;
    if (count && start + (count - 1) * stride + size * components > std::min(data.size(), bv.byteOffset + bv.byteLength))
      throw MeshReadError(fmt::format("{}: {} elements run past its buffer view", what, count));
    for (size_t i = 0; i < count; ++i)
      for (size_t c = 0; c < components; ++c)
        out[i * out_stride + c] = normalized_component(&data[start + i * stride + c * size], component_type, normalized);
  }

  // An accessor as doubles, row-major (count × components), sparse substitutions applied.
  std::vector<double> values(int a, size_t* components_out = nullptr) const {
    if (a < 0 || size_t(a) >= model.accessors.size()) throw MeshReadError(fmt::format("{}: no accessors[{}]", file, a));
    const auto& acc = model.accessors[size_t(a)];
    const size_t comps = size_t(tinygltf::GetNumComponentsInType(uint32_t(acc.type)));
    if (comps == 0) throw MeshReadError(fmt::format("{}: unknown type {}", accessor_name(a), acc.type));
    std::vector<double> out(acc.count * comps, 0.0);
    if (acc.bufferView >= 0) read_dense(acc.bufferView, acc.byteOffset, acc.componentType, acc.normalized, acc.count, comps, accessor_name(a), out, comps);
    if (acc.sparse.isSparse && acc.sparse.count > 0) {
      const size_t n = size_t(acc.sparse.count);
      std::vector<double> idx(n), vals(n * comps);
      read_dense(acc.sparse.indices.bufferView, size_t(acc.sparse.indices.byteOffset), acc.sparse.indices.componentType, false, n, 1,
                 accessor_name(a) + " (sparse indices)", idx, 1);
      read_dense(acc.sparse.values.bufferView, size_t(acc.sparse.values.byteOffset), acc.componentType, acc.normalized, n, comps,
                 accessor_name(a) + " (sparse values)", vals, comps);
      for (size_t i = 0; i < n; ++i) {
        const size_t at = size_t(idx[i]);
        if (at >= acc.count) throw MeshReadError(fmt::format("{}: sparse index {} past its {} elements", accessor_name(a), at, acc.count));
        for (size_t c = 0; c < comps; ++c) out[at * comps + c] = vals[i * comps + c];
      }
    }
    if (components_out) *components_out = comps;
    return out;
  }

  std::vector<double> values_of(int a, size_t want, const std::string& what) const {
    size_t comps = 0;
    auto v = values(a, &comps);
    if (comps != want) throw MeshReadError(fmt::format("{} ({}): {} components, {} expected", accessor_name(a), what, comps, want));
    return v;
  }
};

Mat4 local_matrix(const tinygltf::Node& n) {
  Mat4 m = Mat4::Identity();
  if (n.matrix.size() == 16) {
    for (int c = 0; c < 4; ++c)
      for (int r = 0; r < 4; ++r) m(r, c) = n.matrix[size_t(c * 4 + r)];  // column-major
    return m;
  }
  Eigen::Affine3d t = Eigen::Affine3d::Identity();
  if (n.translation.size() == 3) t.translate(Eigen::Vector3d(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4) t.rotate(Eigen::Quaterniond(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]).normalized());
  if (n.scale.size() == 3) t.scale(Eigen::Vector3d(n.scale[0], n.scale[1], n.scale[2]));
  return t.matrix();
}

std::vector<std::string> target_names(const tinygltf::Mesh& mesh, size_t targets, size_t mesh_index) {
  std::vector<std::string> names;
  if (mesh.extras.Has("targetNames")) {
    const auto& list = mesh.extras.Get("targetNames");
    for (size_t k = 0; k < list.ArrayLen(); ++k) names.push_back(list.Get(int(k)).IsString() ? list.Get(int(k)).Get<std::string>() : "");
  }
  names.resize(std::max(names.size(), targets));
  for (size_t k = 0; k < names.size(); ++k)
    if (names[k].empty()) names[k] = fmt::format("mesh{}_target{}", mesh_index, k);
  return names;
}

// UV = offset + rotation * scale * uv (KHR_texture_transform, how gltfpack
// dequantizes texture coordinates), from the material's first textured slot.
std::array<double, 6> uv_transform(const tinygltf::Model& model, int material) {
  std::array<double, 6> t{1, 0, 0, 1, 0, 0};  // 2x2 column-major, then offset
  if (material < 0 || size_t(material) >= model.materials.size()) return t;
  const auto& m = model.materials[size_t(material)];
  for (const tinygltf::ExtensionMap* ext : {&m.pbrMetallicRoughness.baseColorTexture.extensions, &m.normalTexture.extensions,
                                           &m.pbrMetallicRoughness.metallicRoughnessTexture.extensions}) {
    auto it = ext->find("KHR_texture_transform");
    if (it == ext->end()) continue;
    const auto& v = it->second;
    auto num = [&](const char* key, int i, double dflt) {
      if (!v.Has(key)) return dflt;
      const auto& x = i < 0 ? v.Get(key) : v.Get(key).Get(i);
      return x.IsNumber() ? x.GetNumberAsDouble() : dflt;
    };
    const double sx = num("scale", 0, 1), sy = num("scale", 1, 1), r = num("rotation", -1, 0);
    // The extension's rotation turns UVs clockwise by r (its reference code's matrix).
    t = {std::cos(r) * sx, -std::sin(r) * sx, std::sin(r) * sy, std::cos(r) * sy, num("offset", 0, 0), num("offset", 1, 0)};
    return t;
  }
  return t;
}

// Linear (or step) sampling of one channel's keyframes at time `t`.
double sample(const std::vector<double>& times, const std::vector<double>& values, size_t targets, size_t k, size_t per_key,
              size_t value_at, const std::string& interpolation, double t) {
  auto value = [&](size_t key) { return values[(key * per_key + value_at) * targets + k]; };
  if (times.empty()) return 0;
  if (t <= times.front()) return value(0);
  if (t >= times.back()) return value(times.size() - 1);
  const size_t hi = size_t(std::upper_bound(times.begin(), times.end(), t) - times.begin()), lo = hi - 1;
  if (interpolation == "STEP") return value(lo);
  const double span = times[hi] - times[lo], a = span > 0 ? (t - times[lo]) / span : 0;
  return (1 - a) * value(lo) + a * value(hi);
}

std::vector<GltfClip> clips_of(const tinygltf::Model& model, const Reader& rd, std::vector<std::string>& warnings) {
  std::vector<GltfClip> clips;
  size_t node_channels = 0;
  for (size_t a = 0; a < model.animations.size(); ++a) {
    const auto& anim = model.animations[a];
    GltfClip clip;
    clip.name = anim.name.empty() ? fmt::format("animation{}", a) : anim.name;
    struct Channel { std::vector<double> times, values; size_t targets, per_key, value_at; std::string interpolation; std::vector<size_t> columns; };
    std::vector<Channel> channels;
    std::set<double> times;
    for (const auto& ch : anim.channels) {
      if (ch.target_path != "weights") { ++node_channels; continue; }
      if (ch.target_node < 0 || size_t(ch.target_node) >= model.nodes.size() || model.nodes[size_t(ch.target_node)].mesh < 0) continue;
      const int mesh_index = model.nodes[size_t(ch.target_node)].mesh;
      const auto& mesh = model.meshes[size_t(mesh_index)];
      const size_t targets = mesh.primitives.empty() ? 0 : mesh.primitives[0].targets.size();
      if (targets == 0) continue;
      if (ch.sampler < 0 || size_t(ch.sampler) >= anim.samplers.size())
        throw MeshReadError(fmt::format("{}: animations[{}] has a channel with no sampler {}", rd.file, a, ch.sampler));
      const auto& s = anim.samplers[size_t(ch.sampler)];
      Channel c;
      c.times = rd.values_of(s.input, 1, "clip times");
      c.values = rd.values(s.output);
      c.targets = targets;
      c.interpolation = s.interpolation.empty() ? "LINEAR" : s.interpolation;
      c.per_key = c.interpolation == "CUBICSPLINE" ? 3 : 1;  // in-tangent, value, out-tangent
      c.value_at = c.interpolation == "CUBICSPLINE" ? 1 : 0;
      if (c.values.size() != c.times.size() * c.per_key * targets)
        throw MeshReadError(fmt::format("{}: animations[{}] '{}': {} weights for {} keyframes of {} targets", rd.file, a, clip.name,
                                        c.values.size(), c.times.size(), targets));
      for (size_t i = 1; i < c.times.size(); ++i)
        if (c.times[i] < c.times[i - 1])
          throw MeshReadError(fmt::format("{}: animations[{}] '{}': keyframe time {} goes back from {}", rd.file, a, clip.name, c.times[i], c.times[i - 1]));
      for (const std::string& n : target_names(mesh, targets, size_t(mesh_index))) {
        auto it = std::find(clip.names.begin(), clip.names.end(), n);
        c.columns.push_back(size_t(it - clip.names.begin()));
        if (it == clip.names.end()) clip.names.push_back(n);
      }
      times.insert(c.times.begin(), c.times.end());
      channels.push_back(std::move(c));
    }
    if (channels.empty()) continue;
    clip.times.assign(times.begin(), times.end());
    clip.weights = Eigen::MatrixXd::Zero(Eigen::Index(clip.times.size()), Eigen::Index(clip.names.size()));
    std::vector<bool> filled(clip.names.size(), false);
    for (const Channel& c : channels)
      for (size_t k = 0; k < c.targets; ++k) {
        if (filled[c.columns[k]]) continue;  // one name on two meshes (a head's and its teeth's jawOpen): the first drives it
        filled[c.columns[k]] = true;
        for (size_t f = 0; f < clip.times.size(); ++f)
          clip.weights(Eigen::Index(f), Eigen::Index(c.columns[k])) =
              sample(c.times, c.values, c.targets, k, c.per_key, c.value_at, c.interpolation, clip.times[f]);
      }
    // Times from the clip's first keyframe, as a performance's.
    const double t0 = clip.times.front();
    for (double& t : clip.times) t -= t0;
    clips.push_back(std::move(clip));
  }
  if (node_channels)
    warnings.push_back(fmt::format("{}: {} animation channel(s) move nodes (head and eye rotations, bones): ignored; the morph "
                                   "weights are read", rd.file, node_channels));
  return clips;
}

}  // namespace

std::vector<GltfClip> read_gltf_clips(const std::filesystem::path& file, std::vector<std::string>& warnings) {
  const tinygltf::Model model = load_model(file);
  return clips_of(model, Reader{model, file.string()}, warnings);
}

namespace {

// One primitive's attributes as read: positions, UVs (empty without
// TEXCOORD_0), each morph target's position deltas (empty where it has none)
// and the weights the rest pose carries them at.
struct PrimitiveData {
  std::vector<double> pos, uv;
  std::vector<std::string> names;
  std::vector<std::vector<double>> deltas;
  std::vector<double> rest_weights;
  size_t n = 0;  // vertices
};

// The scene's triangles as one soup, built node by node: every primitive's
// vertices placed in the world, welded to an equal earlier vertex (the same
// place and the same motion in every morph target), its morph targets
// merged by name into the scene's.
class SceneBuilder {
 public:
  SceneBuilder(const tinygltf::Model& model, const Reader& rd, const std::filesystem::path& file, GltfScene& s)
      : model_(model), rd_(rd), file_(file), s_(s) {}

  void visit(int node_index, const Mat4& parent) {
    const auto& node = model_.nodes.at(size_t(node_index));
    const Mat4 world = parent * local_matrix(node);
    if (node.mesh >= 0 && size_t(node.mesh) < model_.meshes.size()) {
      // A skinned mesh ignores its node's transform (glTF 2.0, 5.25): its bind pose is its positions.
      const Mat4 place = node.skin >= 0 ? Mat4::Identity() : world;
      if (node.skin >= 0) ++skinned_;
      meshes_seen_.insert(node.mesh);
      const auto& mesh = model_.meshes[size_t(node.mesh)];
      for (size_t p = 0; p < mesh.primitives.size(); ++p) add_primitive(node, mesh, p, place);
    }
    for (int child : node.children)
      if (child >= 0 && size_t(child) < model_.nodes.size()) visit(child, world);
  }

  // The counts and warnings, and the check that anything was read.
  void finish() {
    s_.meshes = meshes_seen_.size();
    if (skinned_)
      s_.warnings.push_back(fmt::format("{}: {} skinned mesh node(s): skinning ignored, the bind pose read", file_.string(), skinned_));
    if (skipped_primitives_)
      s_.warnings.push_back(
          fmt::format("{}: {} primitive(s) of points or lines (or without positions) skipped", file_.string(), skipped_primitives_));
    if (s_.soup.polygons.empty())
      throw MeshReadError(fmt::format("{}: the scene has no triangles ({} nodes, {} meshes)", file_.string(), model_.nodes.size(),
                                      model_.meshes.size()));
    s_.where = [where = where_](size_t i) { return i < where.size() ? where[i] : std::string("?"); };
  }

 private:
  void add_primitive(const tinygltf::Node& node, const tinygltf::Mesh& mesh, size_t p, const Mat4& place) {
    const auto& prim = mesh.primitives[p];
    const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
    if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
      ++skipped_primitives_;
      return;
    }
    auto pos_it = prim.attributes.find("POSITION");
    if (pos_it == prim.attributes.end()) {
      ++skipped_primitives_;
      return;
    }
    const std::string here = fmt::format("{}: meshes[{}].primitives[{}]", file_.string(), node.mesh, p);
    const PrimitiveData d = read_primitive(node, mesh, prim, pos_it->second, here);
    for (size_t k = 0; k < prim.targets.size(); ++k) {
      if (target_of_.count(d.names[k])) continue;
      target_of_[d.names[k]] = s_.morph_names.size();
      s_.morph_names.push_back(d.names[k]);
      s_.morph_deltas.emplace_back(s_.soup.positions.size(), TriMesh::Point(0, 0, 0));
    }
    std::vector<long> position_of(d.n), uv_of(d.n, -1);
    const auto tf = uv_transform(model_, prim.material);
    const Eigen::Matrix3d linear = place.topLeftCorner<3, 3>();  // what the morph offsets go through
    for (size_t i = 0; i < d.n; ++i) {
      position_of[i] = placed_vertex(d, i, place, linear);
      if (!d.uv.empty()) {
        const double u = d.uv[2 * i], v = d.uv[2 * i + 1];
        uv_of[i] = long(s_.soup.uvs.size());
        // glTF's v runs down the image; Furrow's (OBJ's) up.
        s_.soup.uvs.emplace_back(tf[4] + tf[0] * u + tf[2] * v, 1.0 - (tf[5] + tf[1] * u + tf[3] * v));
      }
    }
    add_triangles(prim, mode, d.n, here, position_of, uv_of);
    ++s_.primitives;
  }

  PrimitiveData read_primitive(const tinygltf::Node& node, const tinygltf::Mesh& mesh, const tinygltf::Primitive& prim, int position_accessor,
                               const std::string& here) const {
    PrimitiveData d;
    d.pos = rd_.values_of(position_accessor, 3, "POSITION");
    d.n = d.pos.size() / 3;
    if (auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end()) {
      d.uv = rd_.values_of(t->second, 2, "TEXCOORD_0");
      if (d.uv.size() / 2 != d.n)
        throw MeshReadError(fmt::format("{}: TEXCOORD_0 has {} vertices, POSITION {}", here, d.uv.size() / 2, d.n));
    }
    d.names = target_names(mesh, prim.targets.size(), size_t(node.mesh));
    d.deltas.resize(prim.targets.size());
    for (size_t k = 0; k < prim.targets.size(); ++k)
      if (auto t = prim.targets[k].find("POSITION"); t != prim.targets[k].end()) {
        d.deltas[k] = rd_.values_of(t->second, 3, "morph target POSITION");
        if (d.deltas[k].size() != d.pos.size())
          throw MeshReadError(fmt::format("{}: morph target {} '{}' has {} vertices, POSITION {}", here, k, d.names[k],
                                          d.deltas[k].size() / 3, d.n));
      }
    d.rest_weights.assign(prim.targets.size(), 0.0);
    for (size_t k = 0; k < std::min(mesh.weights.size(), d.rest_weights.size()); ++k) d.rest_weights[k] = mesh.weights[k];
    for (size_t k = 0; k < std::min(node.weights.size(), d.rest_weights.size()); ++k) d.rest_weights[k] = node.weights[k];
    return d;
  }

  // Vertex i of the primitive placed in the world: the soup position of an
  // equal earlier vertex (welded), or a new one.
  long placed_vertex(const PrimitiveData& d, size_t i, const Mat4& place, const Eigen::Matrix3d& linear) {
    Eigen::Vector3d x(d.pos[3 * i], d.pos[3 * i + 1], d.pos[3 * i + 2]);
    // This vertex's offset in every target of the scene (0 where its mesh lacks one).
    std::vector<TriMesh::Point> motion(s_.morph_deltas.size(), TriMesh::Point(0, 0, 0));
    for (size_t k = 0; k < d.deltas.size(); ++k) {
      if (d.deltas[k].empty()) continue;
      Eigen::Vector3d delta(d.deltas[k][3 * i], d.deltas[k][3 * i + 1], d.deltas[k][3 * i + 2]);
      x += d.rest_weights[k] * delta;
      const Eigen::Vector3d placed = linear * delta;
      motion[target_of_[d.names[k]]] = TriMesh::Point(placed.x(), placed.y(), placed.z());
    }
    const Eigen::Vector3d w = (place * x.homogeneous()).head<3>();
    const std::array<double, 3> key{w.x(), w.y(), w.z()};
    for (size_t candidate : at_position_[key]) {
      bool same = true;
      for (size_t k = 0; k < motion.size() && same; ++k) same = motion[k] == s_.morph_deltas[k][candidate];
      if (same) {
        ++s_.welded;
        return long(candidate);
      }
    }
    const long index = long(s_.soup.positions.size());
    at_position_[key].push_back(s_.soup.positions.size());
    s_.soup.positions.emplace_back(w.x(), w.y(), w.z());
    for (size_t k = 0; k < motion.size(); ++k) s_.morph_deltas[k].push_back(motion[k]);
    return index;
  }

  // The primitive's triangles (a list, strip or fan) into the soup.
  void add_triangles(const tinygltf::Primitive& prim, int mode, size_t n, const std::string& here, const std::vector<long>& position_of,
                     const std::vector<long>& uv_of) {
    std::vector<size_t> idx;
    if (prim.indices >= 0) {
      for (double v : rd_.values_of(prim.indices, 1, "indices")) {
        if (v < 0 || size_t(v) >= n) throw MeshReadError(fmt::format("{}: index {} past its {} vertices", here, v, n));
        idx.push_back(size_t(v));
      }
    } else {
      for (size_t i = 0; i < n; ++i) idx.push_back(i);
    }
    auto add = [&](size_t a, size_t b, size_t c) {
      std::vector<PolygonCorner> poly;
      for (size_t i : {a, b, c}) poly.push_back({position_of[i], uv_of[i]});
      s_.soup.polygon_lines.push_back(where_.size());
      where_.push_back(here);
      s_.soup.polygons.push_back(std::move(poly));
    };
    if (mode == TINYGLTF_MODE_TRIANGLES)
      for (size_t t = 0; t + 2 < idx.size(); t += 3) add(idx[t], idx[t + 1], idx[t + 2]);
    else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
      for (size_t t = 0; t + 2 < idx.size(); ++t) t % 2 ? add(idx[t + 1], idx[t], idx[t + 2]) : add(idx[t], idx[t + 1], idx[t + 2]);
    else
      for (size_t t = 1; t + 1 < idx.size(); ++t) add(idx[0], idx[t], idx[t + 1]);
  }

  const tinygltf::Model& model_;
  const Reader& rd_;
  const std::filesystem::path& file_;
  GltfScene& s_;
  std::vector<std::string> where_;  // per polygon
  std::map<std::string, size_t> target_of_;
  size_t skinned_ = 0, skipped_primitives_ = 0;
  std::set<int> meshes_seen_;
  // Welding: a position key (the doubles' bits) to the soup positions there.
  std::map<std::array<double, 3>, std::vector<size_t>> at_position_;
};

// The scene's root nodes: the default scene's (or the first's), or, in a
// file without scenes, every node that is no node's child.
std::vector<int> scene_roots(const tinygltf::Model& model) {
  if (!model.scenes.empty()) {
    const size_t scene = model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size() ? size_t(model.defaultScene) : 0;
    return model.scenes[scene].nodes;
  }
  std::vector<bool> child(model.nodes.size(), false);
  for (const auto& n : model.nodes)
    for (int c : n.children)
      if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
  std::vector<int> roots;
  for (size_t i = 0; i < model.nodes.size(); ++i)
    if (!child[i]) roots.push_back(int(i));
  return roots;
}

}  // namespace

GltfScene read_gltf(const std::filesystem::path& file) {
  const tinygltf::Model model = load_model(file);
  const Reader rd{model, file.string()};
  GltfScene s;
  s.clips = clips_of(model, rd, s.warnings);
  SceneBuilder builder(model, rd, file, s);
  for (int r : scene_roots(model))
    if (r >= 0 && size_t(r) < model.nodes.size()) builder.visit(r, Mat4::Identity());
  builder.finish();
  return s;
}

}  // namespace furrow
