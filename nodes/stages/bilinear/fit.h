#pragma once
// Fitting the bilinear model to a face (paper Eq. 12–13): a rigid
// (similarity) alignment first (Umeyama), then the identity vector with the
// expression fixed to neutral (Eq. 12), then the expression vector (Eq. 13),
// by regularised least squares on marker vertices or on all vertices,
// alternating (alignment, identity, expression) until the fit stops
// improving. Plain Eigen.
#include <Eigen/Dense>
#include <vector>

#include "base/geometry/similarity.h"
#include "nodes/stages/bilinear/bilinear_model.h"

namespace furrow {

struct FitOptions {
  std::vector<int> markers;       // vertex indices to fit; empty: all vertices
  // The weights' Gaussian prior (mean and spread of the model's training
  // faces): the fit minimises Σ‖model − target‖² + σ²·(α_id·‖(w_id − μ)/s‖²
  // + α_exp·‖(w_exp − μ)/s‖²), the MAP estimate when each marker coordinate is
  // off by noise of RMS σ = marker_noise (model units: measurement noise plus
  // what the model cannot represent). Few markers and many components overfit
  // without it; 0 fits without a prior.
  double marker_noise = 0;
  double identity_prior = 1;    // α_id
  double expression_prior = 1;  // α_exp
  int max_iterations = 200;
  // fit_bilinear_subject only: the subject's identity solved once more on
  // identity_markers over its this many most neutral frames (0: the
  // markers only). 68 landmarks leave most of a face's shape unseen (a neutral
  // procedural face fitted on them is 1.3 mm off over its vertices, on all
  // of them 0.013 mm), and an identity that misses the cheeks and the
  // forehead misses what a person's wrinkles follow. The frames' expressions
  // stay on the markers.
  int identity_frames = 0;
  std::vector<int> identity_markers;  // the vertices that solve uses (empty: all)
  double tolerance = 1e-7;        // relative improvement of the marker RMS that stops the loop
  bool rigid = true;              // estimate a rigid transform (else the target is in model space)
  // Also estimate a scale. Off by default: the model's own identity weights
  // already scale the face, so a free scale makes the fit ambiguous.
  bool with_scale = false;
};

struct FitResult {
  Eigen::VectorXd w_id, w_exp;
  Similarity target_to_model;     // applied to the target before comparing with the model
  double marker_rms = 0;          // RMS distance over the fitted vertices, in model units
  int iterations = 0;
  std::vector<double> history;    // marker RMS after each iteration
};

// `target` is V × 3 with the model's vertex count.
FitResult fit_bilinear(const BilinearModel& model, const Eigen::MatrixX3d& target, const FitOptions& options = {});

// The expression and alignment of one frame with the identity given (Eq. 13
// alone), alternating alignment and expression until the fit stops
// improving.
FitResult fit_bilinear_expression(const BilinearModel& model, const Eigen::MatrixX3d& target, const Eigen::VectorXd& w_id,
                                  const FitOptions& options = {});

// One identity for all frames of one individual, one expression and
// alignment per frame: the paper's way (section 4: "one identity vector for
// each individual and one expression vector for each video frame"). Starts
// from the mean of the frames' own fits, then alternates the frames'
// expressions (fit_bilinear_expression) with one identity solve over every
// frame's markers at once (Eq. 12 with each frame's expression, one prior
// for the subject) until the summed error stops improving.
struct SubjectFit {
  Eigen::VectorXd w_id;
  std::vector<FitResult> frames;      // per frame: w_id (the subject's), w_exp, alignment, marker_rms
  std::vector<Eigen::VectorXd> frame_identities;  // each frame's own identity (fit_bilinear), for comparison
  double marker_rms = 0;              // over all frames' markers
  double frame_identity_marker_rms = 0;  // the same with each frame's own identity
  int iterations = 0;
};
SubjectFit fit_bilinear_subject(const BilinearModel& model, const std::vector<Eigen::MatrixX3d>& targets,
                                const FitOptions& options = {});

// RMS per-vertex distance between two faces (V × 3), and between two of a
// linear model's stacked columns (the same sum, in the same order).
double rms_distance(const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b);
double stacked_rms_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b);

}  // namespace furrow
