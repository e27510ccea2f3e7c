#pragma once
// The GLB container (glTF 2.0's binary form): a 12-byte header, a JSON chunk
// and an optional BIN chunk, each 4-byte aligned. Split before parsing and
// joined after writing, so that the JSON can be rewritten (meshopt decoding,
// meshopt_gltf.h) without a glTF library in between.
//
//   GlbParts p = split_glb(bytes, "face.glb");
//   p.json = rewritten;  p.bin += extra;
//   std::string out = join_glb(p);
//
// Plain C++; no engine dependency.
#include <string>
#include <string_view>

namespace furrow {

struct GlbParts {
  std::string json;  // the JSON chunk's text (trailing padding spaces kept)
  std::string bin;   // the BIN chunk's bytes (empty when there is none)
};

// True when `bytes` start with the GLB magic ("glTF").
bool is_glb(std::string_view bytes);

// Throws std::runtime_error naming `file`: not a GLB, version other than 2,
// a length that disagrees with the data, no JSON chunk first.
GlbParts split_glb(std::string_view bytes, const std::string& file);

// The GLB of these chunks (JSON padded with spaces, BIN with zeros).
std::string join_glb(const GlbParts& parts);

}  // namespace furrow
