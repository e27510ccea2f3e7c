#pragma once
// EXT_meshopt_compression, the glTF extension that gltfpack and three.js's
// example faces (facecap.glb) use: buffer views stored compressed with
// meshoptimizer's vertex and index codecs (and its octahedral, quaternion
// and exponential filters), beside a "fallback" buffer with no data.
// tinygltf does not know it (it rejects the fallback buffer), so a GLB is
// decoded before tinygltf sees it, and compressed when written.
//
//   GlbParts plain = decode_meshopt(split_glb(bytes, file), file);   // parses as any GLB
//   std::string view = encode_meshopt_attributes(data, count, stride);  // for a writer
//
// Plain C++ on meshoptimizer and nlohmann-json; no engine dependency.
#include <cstddef>
#include <string>
#include <string_view>

#include "nodes/stages/mesh_io/glb_container.h"

namespace furrow {

// True when the JSON declares the extension (extensionsUsed).
bool uses_meshopt(const std::string& gltf_json);

// Every compressed view decoded into the BIN chunk (appended), the fallback
// buffers dropped, the extension removed from extensionsUsed/Required.
// Unchanged when the extension is not used. Throws std::runtime_error naming
// `file` and the buffer view: compressed data outside the BIN chunk, an
// unknown mode or filter, data the decoder rejects.
GlbParts decode_meshopt(const GlbParts& glb, const std::string& file);

// meshoptimizer's encodings of one view (the bytes EXT_meshopt_compression's
// ATTRIBUTES and TRIANGLES modes hold). `stride` a multiple of 4, at most 256;
// `indices` a triangle list.
std::string encode_meshopt_attributes(const void* data, size_t count, size_t stride);
std::string encode_meshopt_triangles(const unsigned* indices, size_t count, size_t vertex_count);

}  // namespace furrow
