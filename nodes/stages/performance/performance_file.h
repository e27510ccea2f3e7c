#pragma once
// A performance file of any kind Furrow reads, as a weight track: an ARKit
// CSV in the Live Link Face layout (arkit_csv.h), or a glTF/GLB clip's morph
// weights (a rigged face's captured animation, such as three.js's
// facecap.glb), the names in Furrow's spelling either way (eyeBlinkLeft and
// EyeBlinkLeft both eyeBlink_L).
//
//   std::vector<std::string> warnings;
//   WeightTrack t = read_performance("facecap.glb", {}, warnings);
//
// Plain C++/Eigen; no engine dependency.
#include <filesystem>
#include <string>
#include <vector>

#include "nodes/stages/performance/arkit_csv.h"

namespace furrow {

struct PerformanceOptions {
  double timecode_fps = 60;  // a CSV's timecode rate
  std::string clip;          // a glTF's clip by name ('' : the first with morph weights)
};

// By extension: .csv, .glb, .gltf. Throws std::runtime_error naming the file:
// another extension, a glTF without a clip of morph weights, a clip not there
// (naming those there).
WeightTrack read_performance(const std::filesystem::path& file, const PerformanceOptions& options, std::vector<std::string>& warnings);

// The first `seconds` of a track sampled at `fps` (its frames up to that
// time, the one at it included); seconds <= 0 keeps all.
void keep_first_seconds(WeightTrack& track, double seconds, double fps);

}  // namespace furrow
