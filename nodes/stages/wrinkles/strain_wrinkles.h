#pragma once
// Ground-truth wrinkles the way skin makes them: where the surface
// compresses between a subject's neutral and an expression, it buckles into
// furrows whose crests run across the compression direction, with an
// amplitude that grows with the compressive strain, and a wavelength, depth
// and sharpness that depend on the subject; plus a little static fine detail
// (pores, fine lines) that does not change with expression and grows with age.
//
// Method: per-triangle principal stretches of the neutral → expression map
// (in-plane deformation gradient), compression = 1 − smallest stretch, its
// direction the matching principal axis; both smoothed to vertices as a
// structure tensor. A phase field φ with ∇φ ≈ k·d (k = 2π/wavelength, d the
// sign-aligned compression direction) is solved by sparse least squares so
// crests are coherent lines; displacement = a(c)·(0.3 − ((1+cos φ)/2)^s),
// with φ wobbling and a(c) breaking up along the crests (irregularity), and
// in fold zones one crease along the fold line instead of ripples.
// Plain Eigen/OpenMesh; no engine dependency.
#include <Eigen/Dense>
#include <cstdint>
#include <optional>

#include "base/geometry/tri_mesh.h"

namespace furrow {

// The generator's own version: every node that makes ground-truth wrinkles
// puts it into its version, so a change of the model (not only of a node)
// recomputes what the cache holds. Raise it with every change of the output.
constexpr const char* kWrinkleModelVersion = "w3";

struct WrinkleParams {
  double wavelength = 0.65;       // crest spacing (model units, cm) for an average subject
  double depth = 0.12;            // furrow depth at saturating compression (cm)
  double strain_threshold = 0.03; // compression below which skin stays smooth (at the reference age)
  double strain_saturation = 0.12;  // compression scale at which depth saturates
  double sharpness = 2.5;         // profile exponent: larger gives narrower furrows
  double subject_variation = 0.3; // relative spread of wavelength, depth, sharpness across subjects
  // How far the furrows are from straight, even lines: 0 gives clean
  // parallel crests; 1 the irregularity of real skin (lines that wobble,
  // break off and vary in spacing and depth along their length).
  double irregularity = 1.0;
  // A fold zone (SkinLayout::fold_zone, e.g. the nasolabial fold) gives one
  // crease of this depth relative to a furrow's, where ripples would be.
  double fold_depth = 0.6;
  double fine_detail = 0.02;      // amplitude of the static fine detail (cm) at the reference age
  double fine_detail_size = 0.45; // feature size of the fine detail (cm)
  int smoothing_iterations = 3;   // smoothing of the strain field over vertex neighbours
  uint64_t seed = 1;              // for the irregularity of furrows and the fine detail
};

// The age at which age_effect() changes nothing.
constexpr double kReferenceAge = 35;

// How one subject's skin wrinkles, relative to the average (1 = average).
// Every trait is a smooth function of what it comes from (identity weights,
// age), so that near subjects wrinkle alike and a model can learn it.
struct SubjectTraits {
  double wavelength = 1, depth = 1, sharpness = 1;
  // Relative depth difference between the sides: the subject's left is
  // 1 + asymmetry times as deep as average, the right 1 − asymmetry.
  double asymmetry = 0;
  double age = kReferenceAge;  // years; age_effect() says what it changes
  // Where the subject's irregularity pattern lies, in wavelengths: a shift of
  // the noise domain, so that two people's lines break and wobble in
  // different places, and similar people's in similar ones.
  Eigen::Vector3d pattern_offset = Eigen::Vector3d::Zero();
};

// Deterministic traits from an identity vector: bounded smooth functions
// (tanh of fixed projections) of the weights, within 1 ± variation.
SubjectTraits subject_traits(const Eigen::VectorXd& identity_weights, double variation, double age = kReferenceAge);

// What age does to skin, as multipliers of the parameters at the reference
// age of 35 (documented in docs/wrinkle-model.md): dynamic furrows deepen and
// form at smaller compression, the static fine detail grows. Linear in
// t = (age − 35)/30, the age clamped to 10..95:
//   dynamic depth     1 + 0.4·t    (20: 0.8, 35: 1, 50: 1.2, 65: 1.4, 80: 1.6)
//   strain threshold  1 − 0.3·t    (older skin folds at smaller compression)
//   static detail     1 + 0.5·t    (20: 0.75, 50: 1.25, 80: 1.75)
// Age leaves the lines' spacing alone: a change of spacing moves crests far
// from their anchor by whole wavelengths, and a learning that must find a
// person's lines from their age would lose them.
struct AgeEffect {
  double dynamic_depth = 1, strain_threshold = 1, static_detail = 1;
};
AgeEffect age_effect(double age);

// Where each vertex lies on the face, for what depends on the region
// (skin_layout.h builds it from a face model's landmarks). Every field may
// be empty: the generator then treats the face as one region.
struct SkinLayout {
  // V × 3 coordinates the irregularity and fine detail are evaluated at:
  // the same point of skin for every subject (e.g. the model's mean face),
  // so the pattern belongs to the skin, not to where a subject's face is.
  Eigen::MatrixX3d pattern;
  Eigen::VectorXd depth_scale;   // V: a region's furrow depth relative to the average
  Eigen::VectorXd side;          // V: −1 (the subject's right) .. 1 (left), for asymmetry
  Eigen::VectorXd fold_zone;     // V, 0..1: where ripples give way to one crease
  Eigen::VectorXd fold_profile;  // V, 0..1: the crease's cross-section (1 on its line)
  // Where crests are anchored (in pattern coordinates): a subject's
  // wavelength moves its crests the more the further they are from here, so
  // it should lie among the wrinkles (between the eyes), not, as the face's
  // centroid does, below them. Unset: the centroid of the pattern.
  std::optional<Eigen::Vector3d> origin;
};

struct WrinkleFields {
  Eigen::VectorXd compression;   // per vertex, 0 = none
  Eigen::MatrixX3d direction;    // per vertex, unit compression direction (neutral frame)
  Eigen::VectorXd phase;         // per vertex
};

// Per-vertex displacement along the expression face's normal. Positions are
// V × 3. `fields`, when given, receives the intermediate fields.
// `pattern_expression`: the layout's pattern face (the model's mean face)
// performing the same expression; given, the crests' phase comes from its
// compression, so every subject's lines lie on the same skin, and the
// subject's own compression sets only how deep they are.
Eigen::VectorXd strain_wrinkles(const TriMesh& topology, const Eigen::MatrixX3d& neutral_positions,
                                const Eigen::MatrixX3d& expression_positions, const WrinkleParams& params,
                                const SubjectTraits& traits = {}, WrinkleFields* fields = nullptr,
                                const SkinLayout& layout = {}, const Eigen::MatrixX3d& pattern_expression = {});

// The static fine detail alone (what the skin carries at rest), per vertex.
Eigen::VectorXd static_detail(const Eigen::MatrixX3d& pattern_positions, const WrinkleParams& params,
                              const SubjectTraits& traits);

// Per-vertex compression and direction alone (used by tests and figures).
WrinkleFields compression_field(const TriMesh& topology, const Eigen::MatrixX3d& neutral_positions,
                                const Eigen::MatrixX3d& expression_positions, int smoothing_iterations);

// Positions moved along their vertex normals by per-vertex displacement.
Eigen::MatrixX3d displace_along_normals(const TriMesh& topology, const Eigen::MatrixX3d& positions,
                                        const Eigen::VectorXd& displacement);

}  // namespace furrow
