#pragma once
// Synthetic captures with a ground truth: subjects of a face model perform
// smooth expression trajectories (a session script or random targets); each frame's coarse face, detailed
// face (coarse + strain-driven wrinkles) and true weights are written in the
// capture folder format, and the detailed faces are rendered into a real
// video file with OpenCV's VideoWriter (Motion-JPEG AVI).
#include <filesystem>
#include <functional>

#include "nodes/stages/capture/capture.h"
#include "nodes/stages/face_model/face_model.h"
#include "nodes/stages/wrinkles/strain_wrinkles.h"

namespace furrow {

struct SyntheticCaptureOptions {
  double seconds = 4;           // per subject
  double fps = 30;
  int video_width = 160, video_height = 200;
  std::vector<std::string> expressions;  // the expressions performed (empty: all)
  // What a subject performs besides each expression alone. People mostly
  // move both sides of the face at once (a frown, a smile, raised brows),
  // and the wrinkles of a bilateral or multi-region expression are not the
  // sum of its parts (strain thresholds and saturates): a model that never
  // saw both brows raised together keeps little of that forehead's furrows.
  bool bilateral = true;              // X_L + X_R for every sided pair of `expressions`
  std::vector<std::string> gestures;  // more, as entries "a=1+b=0.6" (expression_from_entry)
  // "session": every subject goes through all performances in a shuffled
  // order (again and again); "random": independent random targets.
  std::string protocol = "session";
  // Performances every session opens with, in order and at max_weight,
  // before its shuffled script (session protocol only): a capture
  // protocol's standard set. With a few seconds per person the shuffled
  // script reaches a third of the performances, so without an opening a
  // given expression is seen on a third of the people, and how its
  // wrinkles differ from person to person is what a learning then misses.
  std::vector<std::string> opening;
  double keyframe_interval = 0.8;  // seconds between expression targets
  int max_active = 2;              // expressions active at once
  double max_weight = 1.0;
  uint64_t seed = 1;
  WrinkleParams wrinkles;
  // Each subject's age in years (one per row of identities), or empty: every
  // subject is `age` years old.
  std::vector<double> ages;
  double age = kReferenceAge;
  // Each subject captured in this many sessions (folders s00a, s00b, ... of
  // the same subject), `session_years` apart in age around the subject's
  // age, sharing its `seconds`: a learning then sees one person at several
  // ages and can tell what age does from who the person is.
  int sessions = 1;
  double session_years = 30;
  std::string face_model_reference;  // written into capture.yaml
};

// Writes one capture folder per row of `identities` (s00, s01, ...) and a
// captures.yaml under `root`, which must not exist yet or be empty.
// `progress(done, total)` counts frames.
void write_synthetic_captures(const std::filesystem::path& root, const FaceModel& model, const Eigen::MatrixXd& identities,
                              const SyntheticCaptureOptions& options, const std::function<void(int, int)>& progress = {});

// What the options perform, one row of expression weights each: every
// expression alone, then the bilateral pairs, then the gestures.
Eigen::MatrixXd capture_performances(const FaceModel& model, const SyntheticCaptureOptions& options);

// The expression weights of one subject at every frame (frames × E).
Eigen::MatrixXd expression_trajectory(const FaceModel& model, const SyntheticCaptureOptions& options, uint64_t subject_seed);

}  // namespace furrow
