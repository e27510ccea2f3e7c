#pragma once
// Capture folders: one subject's performance as a video plus per-frame
// geometry. Layout (see README.md, "Capture folders"):
//
//   capture.yaml      format, subject, fps, frames, units, face model, file patterns
//   video.avi         the performance (any codec OpenCV decodes)
//   topology.obj      faces and UVs shared by every frame (vertex order of the frame files)
//   coarse/%06d.npy   per-frame coarse positions, V×3 float32 (or .obj / .ply meshes)
//   detailed/%06d.npy per-frame detailed positions (coarse + wrinkles), or instead
//   displacement/%06d.npy  per-frame displacement along the coarse normal, V float32
//   weights.csv       optional: frame, identity weights, expression weights per row
//
// A folder with captures.yaml (`subjects: [folder, ...]`) groups several.
// Plain OpenCV/yaml-cpp/Eigen; no engine dependency.
#include <Eigen/Dense>
#include <filesystem>
#include <functional>
#include <limits>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "base/geometry/tri_mesh.h"

namespace furrow {

struct CaptureError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

struct CaptureInfo {
  std::filesystem::path folder;
  std::string subject;
  double fps = 30;
  int frames = 0;
  std::string units = "cm";
  std::string face_model;  // a reference, e.g. "procedural rows=108" or a folder
  std::string video = "video.avi";
  std::string topology = "topology.obj";
  std::string coarse;        // pattern with %06d, or empty
  std::string detailed;      // pattern, or empty
  std::string displacement;  // pattern, or empty
  std::string weights;       // csv, or empty
  std::vector<std::string> expression_names;
  // The subject's age in years (optional `age:`); NaN where the capture
  // does not say. Wrinkles deepen with age, and the learning takes it as
  // an input beside identity and expression.
  double age = std::numeric_limits<double>::quiet_NaN();
};

// Reads capture.yaml; errors name the file and line.
CaptureInfo read_capture_info(const std::filesystem::path& folder);
void write_capture_info(const CaptureInfo& info, const std::filesystem::path& file);
// The capture folders under `path`: itself (capture.yaml) or those of captures.yaml.
std::vector<std::filesystem::path> capture_folders(const std::filesystem::path& path);

// A frame file (.npy, C order; base/io/npy.h writes them) as floats.
std::vector<float> read_npy_f32(const std::filesystem::path& file, std::vector<size_t>* shape = nullptr);

// One ingested frame.
struct CaptureFrame {
  std::string subject;
  int source_frame = 0;     // index in the capture's own frame rate
  double time = 0;          // seconds
  cv::Mat thumbnail;        // 8-bit BGR, may be empty
  Eigen::MatrixX3d coarse;  // V × 3 positions, empty for a frames-only video
  Eigen::VectorXd displacement;  // V, along the coarse normal; empty for frames-only
  Eigen::VectorXd identity, expression;  // true weights if the capture has them
  double age = std::numeric_limits<double>::quiet_NaN();  // the subject's, NaN where unknown
};

struct IngestOptions {
  double fps = 10;          // target rate (the paper: 10 fps)
  int thumbnail_width = 96;
  int max_frames = 0;       // 0: all
  bool strict = false;      // a damaged video is a CaptureError rather than a VideoCheck to warn about
};

// What decoding a video found against what its container states: frames
// missing at the end (a cut file) or skipped inside (the decoder jumped
// over packets it could not decode; the frame positions show the gap), and
// the decoder's own errors (decoder_log.h: a damaged packet it patched over
// still gives a frame).
struct VideoCheck {
  std::filesystem::path file;
  int decoded = 0;    // frames decoded
  int stated = 0;     // the container's frame count (0: it states none)
  int skipped = 0;    // frames jumped over inside the video
  int first_bad = -1; // the first frame missing or skipped; -1: none
  int decode_errors = 0;       // the decoder's messages at error level
  int first_error_frame = -1;  // the frame being read at the first of them (the decoder may work a few ahead)
  std::string first_error;     // its text
  bool complete() const { return first_bad < 0; }              // every frame the container states is there
  bool intact() const { return complete() && decode_errors == 0; }  // and decoded without an error
  // "video.avi: 232 of 270 frames decoded (38 skipped inside); the first frame missing is 3;
  //  41 decoder errors, the first while reading frame 3: ..."
  std::string describe() const;
};

struct IngestResult {
  std::vector<CaptureFrame> frames;
  TriMesh topology;         // empty for a frames-only video
  std::vector<std::string> expression_names;
  int source_frames = 0;    // frames decoded before resampling
  std::vector<VideoCheck> damaged;  // videos that decoded short or with errors (none with `strict`: that throws)
};

// Which source frames a resampling from `source_fps` to `target_fps` keeps:
// for each target time k/target_fps the nearest source frame (no repeats;
// every frame when the target is not slower).
std::vector<int> resample_frames(int source_count, double source_fps, double target_fps);

// A capture folder, a folder of captures, or a plain video (frames only).
// `progress(done, total)` is called per decoded frame. With a `sink`, each
// frame goes to it as soon as it is made, in order, and the result's
// `frames` stays empty: a 10,000-frame capture is never held. A check that
// fails at a video's end (it decodes short) throws after the frames before it
// were handed on.
using FrameSink = std::function<void(CaptureFrame&& frame)>;
IngestResult ingest_capture(const std::filesystem::path& path, const IngestOptions& options,
                            const std::function<void(int, int)>& progress = {}, const FrameSink& sink = {});

// Per-vertex (detailed − coarse) · n_coarse.
Eigen::VectorXd normal_displacement(const TriMesh& topology, const Eigen::MatrixX3d& coarse,
                                    const Eigen::MatrixX3d& detailed);

}  // namespace furrow
