#include "nodes/mesh_io/gltf_reader.h"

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

#include "nodes/mesh_io/glb_container.h"
#include "nodes/mesh_io/meshopt_gltf.h"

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

GltfScene read_gltf(const std::filesystem::path& file) {
  const tinygltf::Model model = load_model(file);
  const Reader rd{model, file.string()};
  GltfScene s;
  s.clips = clips_of(model, rd, s.warnings);
  std::vector<std::string> where;  // per polygon
  std::map<std::string, size_t> target_of;
  size_t skinned = 0, skipped_primitives = 0;
  std::set<int> meshes_seen;
  // Welding: a position key (the doubles' bits) to the soup positions there.
  std::map<std::array<double, 3>, std::vector<size_t>> at_position;

  auto visit = [&](auto&& self, int node_index, const Mat4& parent) -> void {
    const auto& node = model.nodes.at(size_t(node_index));
    const Mat4 world = parent * local_matrix(node);
    if (node.mesh >= 0 && size_t(node.mesh) < model.meshes.size()) {
      // A skinned mesh ignores its node's transform (glTF 2.0, 5.25): its bind pose is its positions.
      const Mat4 place = node.skin >= 0 ? Mat4::Identity() : world;
      if (node.skin >= 0) ++skinned;
      meshes_seen.insert(node.mesh);
      const auto& mesh = model.meshes[size_t(node.mesh)];
      for (size_t p = 0; p < mesh.primitives.size(); ++p) {
        const auto& prim = mesh.primitives[p];
        const int mode = prim.mode < 0 ? TINYGLTF_MODE_TRIANGLES : prim.mode;
        if (mode != TINYGLTF_MODE_TRIANGLES && mode != TINYGLTF_MODE_TRIANGLE_STRIP && mode != TINYGLTF_MODE_TRIANGLE_FAN) {
          ++skipped_primitives;
          continue;
        }
        auto pos_it = prim.attributes.find("POSITION");
        if (pos_it == prim.attributes.end()) { ++skipped_primitives; continue; }
        const std::string here = fmt::format("{}: meshes[{}].primitives[{}]", file.string(), node.mesh, p);
        const auto pos = rd.values_of(pos_it->second, 3, "POSITION");
        const size_t n = pos.size() / 3;
        std::vector<double> uv;
        if (auto t = prim.attributes.find("TEXCOORD_0"); t != prim.attributes.end()) {
          uv = rd.values_of(t->second, 2, "TEXCOORD_0");
          if (uv.size() / 2 != n) throw MeshReadError(fmt::format("{}: TEXCOORD_0 has {} vertices, POSITION {}", here, uv.size() / 2, n));
        }
        const auto names = target_names(mesh, prim.targets.size(), size_t(node.mesh));
        std::vector<std::vector<double>> deltas(prim.targets.size());
        for (size_t k = 0; k < prim.targets.size(); ++k)
          if (auto d = prim.targets[k].find("POSITION"); d != prim.targets[k].end()) {
            deltas[k] = rd.values_of(d->second, 3, "morph target POSITION");
            if (deltas[k].size() != pos.size())
              throw MeshReadError(fmt::format("{}: morph target {} '{}' has {} vertices, POSITION {}", here, k, names[k], deltas[k].size() / 3, n));
          }
        std::vector<double> rest_weights(prim.targets.size(), 0.0);
        for (size_t k = 0; k < std::min(mesh.weights.size(), rest_weights.size()); ++k) rest_weights[k] = mesh.weights[k];
        for (size_t k = 0; k < std::min(node.weights.size(), rest_weights.size()); ++k) rest_weights[k] = node.weights[k];
        for (size_t k = 0; k < prim.targets.size(); ++k) {
          if (target_of.count(names[k])) continue;
          target_of[names[k]] = s.morph_names.size();
          s.morph_names.push_back(names[k]);
          s.morph_deltas.emplace_back(s.soup.positions.size(), TriMesh::Point(0, 0, 0));
        }
        // This primitive's vertices: placed, welded to an equal earlier one (same place, same motion).
        const Eigen::Matrix3d linear = place.topLeftCorner<3, 3>();
        std::vector<long> position_of(n), uv_of(n, -1);
        const auto tf = uv_transform(model, prim.material);
        for (size_t i = 0; i < n; ++i) {
          Eigen::Vector3d x(pos[3 * i], pos[3 * i + 1], pos[3 * i + 2]);
          // This vertex's offset in every target of the scene (0 where its mesh lacks one).
          std::vector<TriMesh::Point> motion(s.morph_deltas.size(), TriMesh::Point(0, 0, 0));
          for (size_t k = 0; k < deltas.size(); ++k) {
            if (deltas[k].empty()) continue;
            Eigen::Vector3d d(deltas[k][3 * i], deltas[k][3 * i + 1], deltas[k][3 * i + 2]);
            x += rest_weights[k] * d;
            const Eigen::Vector3d placed = linear * d;
            motion[target_of[names[k]]] = TriMesh::Point(placed.x(), placed.y(), placed.z());
          }
          const Eigen::Vector3d w = (place * x.homogeneous()).head<3>();
          const std::array<double, 3> key{w.x(), w.y(), w.z()};
          long found = -1;
          for (size_t candidate : at_position[key]) {
            bool same = true;
            for (size_t k = 0; k < motion.size() && same; ++k) same = motion[k] == s.morph_deltas[k][candidate];
            if (same) { found = long(candidate); break; }
          }
          if (found >= 0) {
            position_of[i] = found;
            ++s.welded;
          } else {
            position_of[i] = long(s.soup.positions.size());
            at_position[key].push_back(s.soup.positions.size());
            s.soup.positions.emplace_back(w.x(), w.y(), w.z());
            for (size_t k = 0; k < motion.size(); ++k) s.morph_deltas[k].push_back(motion[k]);
          }
          if (!uv.empty()) {
            const double u = uv[2 * i], v = uv[2 * i + 1];
            uv_of[i] = long(s.soup.uvs.size());
            // glTF's v runs down the image; Furrow's (OBJ's) up.
            s.soup.uvs.emplace_back(tf[4] + tf[0] * u + tf[2] * v, 1.0 - (tf[5] + tf[1] * u + tf[3] * v));
          }
        }
        std::vector<size_t> idx;
        if (prim.indices >= 0) {
          for (double v : rd.values_of(prim.indices, 1, "indices")) {
            if (v < 0 || size_t(v) >= n) throw MeshReadError(fmt::format("{}: index {} past its {} vertices", here, v, n));
            idx.push_back(size_t(v));
          }
        } else {
          for (size_t i = 0; i < n; ++i) idx.push_back(i);
        }
        auto add = [&](size_t a, size_t b, size_t c) {
          std::vector<PolygonCorner> poly;
          for (size_t i : {a, b, c}) poly.push_back({position_of[i], uv_of[i]});
          s.soup.polygon_lines.push_back(where.size());
          where.push_back(here);
          s.soup.polygons.push_back(std::move(poly));
        };
        if (mode == TINYGLTF_MODE_TRIANGLES)
          for (size_t t = 0; t + 2 < idx.size(); t += 3) add(idx[t], idx[t + 1], idx[t + 2]);
        else if (mode == TINYGLTF_MODE_TRIANGLE_STRIP)
          for (size_t t = 0; t + 2 < idx.size(); ++t) t % 2 ? add(idx[t + 1], idx[t], idx[t + 2]) : add(idx[t], idx[t + 1], idx[t + 2]);
        else
          for (size_t t = 1; t + 1 < idx.size(); ++t) add(idx[0], idx[t], idx[t + 1]);
        ++s.primitives;
      }
    }
    for (int child : node.children)
      if (child >= 0 && size_t(child) < model.nodes.size()) self(self, child, world);
  };

  std::vector<int> roots;
  if (!model.scenes.empty()) {
    const size_t scene = model.defaultScene >= 0 && size_t(model.defaultScene) < model.scenes.size() ? size_t(model.defaultScene) : 0;
    roots = model.scenes[scene].nodes;
  } else {
    std::vector<bool> child(model.nodes.size(), false);
    for (const auto& n : model.nodes)
      for (int c : n.children)
        if (c >= 0 && size_t(c) < child.size()) child[size_t(c)] = true;
    for (size_t i = 0; i < model.nodes.size(); ++i)
      if (!child[i]) roots.push_back(int(i));
  }
  for (int r : roots)
    if (r >= 0 && size_t(r) < model.nodes.size()) visit(visit, r, Mat4::Identity());
  s.meshes = meshes_seen.size();
  if (skinned)
    s.warnings.push_back(fmt::format("{}: {} skinned mesh node(s): skinning ignored, the bind pose read", file.string(), skinned));
  if (skipped_primitives)
    s.warnings.push_back(fmt::format("{}: {} primitive(s) of points or lines (or without positions) skipped", file.string(), skipped_primitives));
  if (s.soup.polygons.empty())
    throw MeshReadError(fmt::format("{}: the scene has no triangles ({} nodes, {} meshes)", file.string(), model.nodes.size(), model.meshes.size()));
  s.where = [where](size_t i) { return i < where.size() ? where[i] : std::string("?"); };
  return s;
}

}  // namespace furrow
