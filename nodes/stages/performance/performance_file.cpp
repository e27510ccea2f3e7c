#include "nodes/stages/performance/performance_file.h"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <stdexcept>

#include "base/io/file_extension.h"
#include "nodes/stages/mesh_io/gltf_reader.h"

namespace furrow {

namespace {

WeightTrack gltf_track(const std::filesystem::path& file, const std::string& wanted, std::vector<std::string>& warnings) {
  std::vector<GltfClip> clips;
  try {
    clips = read_gltf_clips(file, warnings);
  } catch (const MeshReadError& e) {
    throw std::runtime_error(e.what());
  }
  if (clips.empty())
    throw std::runtime_error(fmt::format("{}: no animation clip moves morph weights, so it has nothing to perform: give a performance "
                                         "that has one (a glTF clip, an ARKit CSV), or none to play the keyframes", file.string()));
  const GltfClip* clip = &clips.front();
  if (!wanted.empty()) {
    auto it = std::find_if(clips.begin(), clips.end(), [&](const GltfClip& c) { return c.name == wanted; });
    if (it == clips.end()) {
      std::vector<std::string> names;
      for (const auto& c : clips) names.push_back(c.name);
      throw std::runtime_error(fmt::format("{}: no clip '{}'; its clips with morph weights: {}", file.string(), wanted, fmt::join(names, ", ")));
    }
    clip = &*it;
  }
  if (clips.size() > 1 && wanted.empty())
    warnings.push_back(fmt::format("{}: {} clips; playing the first, '{}'", file.string(), clips.size(), clip->name));
  WeightTrack t;
  for (const std::string& n : clip->names) t.names.push_back(rig_expression_name(n));
  t.times = clip->times;
  t.weights = clip->weights;
  return t;
}

}  // namespace

WeightTrack read_performance(const std::filesystem::path& file, const PerformanceOptions& options, std::vector<std::string>& warnings) {
  const std::string ext = lower_extension(file);
  if (ext == ".csv") return read_arkit_csv(file, {options.timecode_fps}, warnings);
  if (ext == ".glb" || ext == ".gltf") return gltf_track(file, options.clip, warnings);
  throw std::runtime_error(fmt::format("{}: a performance is an ARKit CSV (.csv, the Live Link Face layout) or a glTF clip (.glb, "
                                       ".gltf), not '{}'", file.string(), ext));
}

void keep_first_seconds(WeightTrack& track, double seconds, double fps) {
  if (seconds <= 0) return;
  const Eigen::Index keep = std::min<Eigen::Index>(track.weights.rows(), Eigen::Index(std::floor(seconds * fps + 1e-9)) + 1);
  track.weights.conservativeResize(keep, Eigen::NoChange);
  track.times.resize(size_t(keep));
}

}  // namespace furrow
