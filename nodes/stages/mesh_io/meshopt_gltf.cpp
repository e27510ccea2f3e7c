#include "nodes/stages/mesh_io/meshopt_gltf.h"

#include <fmt/format.h>
#include <meshoptimizer.h>

#include <map>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <vector>

namespace furrow {

namespace {
constexpr const char* kExt = "EXT_meshopt_compression";
constexpr const char* kFallback = "EXT_meshopt_fallback";

void drop_extension_name(nlohmann::json& j, const char* list) {
  if (!j.contains(list)) return;
  nlohmann::json kept = nlohmann::json::array();
  for (auto& e : j[list])
    if (e != kExt && e != kFallback) kept.push_back(e);
  if (kept.empty()) j.erase(list);
  else j[list] = kept;
}

std::string decode_view(const nlohmann::json& ext, std::string_view bin, size_t view, const std::string& file) {
  const size_t offset = ext.value("byteOffset", size_t(0)), length = ext.at("byteLength").get<size_t>();
  const size_t count = ext.at("count").get<size_t>(), stride = ext.at("byteStride").get<size_t>();
  const std::string mode = ext.at("mode").get<std::string>(), filter = ext.value("filter", std::string("NONE"));
  if (offset + length > bin.size())
    throw std::runtime_error(fmt::format("{}: bufferViews[{}]: its compressed bytes {}..{} run past the BIN chunk ({} bytes)", file,
                                         view, offset, offset + length, bin.size()));
  const auto* src = reinterpret_cast<const unsigned char*>(bin.data() + offset);
  std::string out(count * stride, '\0');
  int rc = 0;
  if (mode == "ATTRIBUTES") rc = meshopt_decodeVertexBuffer(out.data(), count, stride, src, length);
  else if (mode == "TRIANGLES") rc = meshopt_decodeIndexBuffer(out.data(), count, stride, src, length);
  else if (mode == "INDICES") rc = meshopt_decodeIndexSequence(out.data(), count, stride, src, length);
  else throw std::runtime_error(fmt::format("{}: bufferViews[{}]: unknown {} mode '{}'", file, view, kExt, mode));
  if (rc != 0)
    throw std::runtime_error(fmt::format("{}: bufferViews[{}]: meshoptimizer could not decode it ({} mode, error {}): corrupt data", file,
                                         view, mode, rc));
  if (filter == "OCTAHEDRAL") meshopt_decodeFilterOct(out.data(), count, stride);
  else if (filter == "QUATERNION") meshopt_decodeFilterQuat(out.data(), count, stride);
  else if (filter == "EXPONENTIAL") meshopt_decodeFilterExp(out.data(), count, stride);
  else if (filter != "NONE") throw std::runtime_error(fmt::format("{}: bufferViews[{}]: unknown {} filter '{}'", file, view, kExt, filter));
  return out;
}
}  // namespace

bool uses_meshopt(const std::string& gltf_json) {
  if (gltf_json.find(kExt) == std::string::npos) return false;
  const auto j = nlohmann::json::parse(gltf_json, nullptr, false);
  if (j.is_discarded() || !j.contains("extensionsUsed")) return false;
  for (auto& e : j["extensionsUsed"])
    if (e == kExt) return true;
  return false;
}

GlbParts decode_meshopt(const GlbParts& glb, const std::string& file) {
  if (!uses_meshopt(glb.json)) return glb;
  nlohmann::json j = nlohmann::json::parse(glb.json);
  auto& buffers = j.at("buffers");
  // The buffer the BIN chunk is: the first with no uri.
  long bin_buffer = -1;
  for (size_t b = 0; b < buffers.size() && bin_buffer < 0; ++b)
    if (!buffers[b].contains("uri")) bin_buffer = long(b);
  if (bin_buffer < 0) throw std::runtime_error(fmt::format("{}: {} in a GLB with no BIN chunk buffer", file, kExt));
  GlbParts out;
  out.bin = glb.bin;
  auto& views = j.at("bufferViews");
  for (size_t v = 0; v < views.size(); ++v) {
    auto& view = views[v];
    if (!view.contains("extensions") || !view["extensions"].contains(kExt)) continue;
    const auto& ext = view["extensions"][kExt];
    if (ext.at("buffer").get<long>() != bin_buffer)
      throw std::runtime_error(fmt::format("{}: bufferViews[{}]: compressed data in buffers[{}], not the GLB's BIN chunk (Furrow "
                                           "decodes {} in self-contained GLBs)", file, v, ext.at("buffer").get<long>(), kExt));
    const std::string decoded = decode_view(ext, glb.bin, v, file);
    while (out.bin.size() % 16) out.bin.push_back('\0');
    view["buffer"] = bin_buffer;
    view["byteOffset"] = out.bin.size();
    view["byteLength"] = decoded.size();
    out.bin += decoded;
    view["extensions"].erase(kExt);
    if (view["extensions"].empty()) view.erase("extensions");
  }
  // Only buffers a view still uses stay (the fallback ones go), renumbered.
  std::vector<bool> used(buffers.size(), false);
  for (auto& view : views) used[view.at("buffer").get<size_t>()] = true;
  std::map<size_t, size_t> renumber;
  nlohmann::json kept = nlohmann::json::array();
  for (size_t b = 0; b < buffers.size(); ++b)
    if (used[b]) {
      renumber[b] = kept.size();
      nlohmann::json buffer = buffers[b];
      if (long(b) == bin_buffer) buffer["byteLength"] = out.bin.size();
      if (buffer.contains("extensions")) buffer["extensions"].erase(kFallback);
      kept.push_back(buffer);
    }
  for (auto& view : views) view["buffer"] = renumber.at(view.at("buffer").get<size_t>());
  j["buffers"] = kept;
  drop_extension_name(j, "extensionsUsed");
  drop_extension_name(j, "extensionsRequired");
  out.json = j.dump();
  return out;
}

std::string encode_meshopt_attributes(const void* data, size_t count, size_t stride) {
  if (stride % 4 || stride == 0 || stride > 256) throw std::invalid_argument("encode_meshopt_attributes: stride must be 4..256, a multiple of 4");
  std::string out(meshopt_encodeVertexBufferBound(count, stride), '\0');
  out.resize(meshopt_encodeVertexBuffer(reinterpret_cast<unsigned char*>(out.data()), out.size(), data, count, stride));
  return out;
}

std::string encode_meshopt_triangles(const unsigned* indices, size_t count, size_t vertex_count) {
  if (count % 3) throw std::invalid_argument("encode_meshopt_triangles: not a triangle list");
  std::string out(meshopt_encodeIndexBufferBound(count, vertex_count), '\0');
  out.resize(meshopt_encodeIndexBuffer(reinterpret_cast<unsigned char*>(out.data()), out.size(), indices, count));
  return out;
}

}  // namespace furrow
