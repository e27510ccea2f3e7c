#pragma once
// A performance captured as ARKit blendshape weights, in the CSV layout
// Live Link Face writes: a header `Timecode,BlendShapeCount,EyeBlinkLeft,...`
// (the 52 ARKit names, then the head's and eyes' rotations), one row per
// captured frame, the timecode `hh:mm:ss:frame.fraction` (the fraction is of
// a frame, at the capture's timecode rate). Columns are read by name (the
// app writes JawRight before JawLeft); rotations are kept apart from the
// weights; unknown columns are reported, missing ARKit names are zero.
//
//   WeightTrack t = read_arkit_csv("take.csv", {60}, warnings);
//   t.names[k];                // "jawOpen", "eyeBlink_L": Furrow's (ICT's) spelling of ARKit's
//   t.weights(frame, k);       // 0-1
//   WeightTrack r = resample(t, 30);   // at the graph's fps, linear between frames
//
// Plain C++/Eigen; no engine dependency.
#include <Eigen/Dense>
#include <filesystem>
#include <string>
#include <vector>

namespace furrow {

struct WeightTrack {
  std::vector<std::string> names;  // per column of `weights`: Furrow's spelling (eyeBlink_L, jawOpen, browInnerUp)
  std::vector<double> times;       // seconds from the first frame, one per row, never decreasing
  Eigen::MatrixXd weights;         // frames × names
};

struct ArkitCsvOptions {
  double timecode_fps = 60;  // the capture's timecode rate: what the timecode's frame field counts
};

// ARKit's name in Furrow's (and ICT-FaceKit's) spelling: the first letter
// lowered, a trailing Left/Right as _L/_R where it is the side
// (EyeBlinkLeft -> eyeBlink_L, JawOpen -> jawOpen), kept where it is the
// direction (JawLeft -> jawLeft, MouthRight -> mouthRight).
std::string furrow_expression_name(const std::string& arkit_name);
// A rig's target name in Furrow's spelling: what follows the last '.', ':'
// or '|' (a DCC tool's node or namespace: facecap.glb's
// "blendShape1.jawOpen", Maya's "head:jawOpen"), then as above.
std::string rig_expression_name(const std::string& rig_name);
// The 52 ARKit blendshape names, as ARKit spells them.
const std::vector<std::string>& arkit_blendshape_names();

// Throws std::runtime_error naming the file and line: no header (an empty
// file), a header not starting with Timecode and BlendShapeCount, a row of
// another length, a cell that is not a number, a bad timecode, a time before
// the row above's, no rows. Unknown columns and rotations go to `warnings`
// (one line each kind), rotations dropped.
WeightTrack read_arkit_csv(const std::filesystem::path& file, const ArkitCsvOptions& options, std::vector<std::string>& warnings);

// The track at `fps` from its first time to its last, each weight linear
// between the captured frames around it (a repeated time keeps the later row).
// Throws std::invalid_argument for fps <= 0.
WeightTrack resample(const WeightTrack& track, double fps);

}  // namespace furrow
