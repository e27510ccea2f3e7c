#pragma once
// Ground-truth wrinkles the way skin makes them: where the surface
// compresses between a subject's neutral and an expression, it buckles into
// furrows whose crests run across the compression direction, with an
// amplitude that grows with the compressive strain, and a wavelength, depth
// and sharpness that depend on the subject; plus a little static fine detail
// (pores, fine lines) that does not change with expression.
//
// Method: per-triangle principal stretches of the neutral → expression map
// (in-plane deformation gradient), compression = 1 − smallest stretch, its
// direction the matching principal axis; both smoothed to vertices as a
// structure tensor. A phase field φ with ∇φ ≈ k·d (k = 2π/wavelength, d the
// sign-aligned compression direction) is solved by sparse least squares so
// crests are coherent lines; displacement = a(c)·(0.3 − ((1+cos φ)/2)^s).
// Plain Eigen/OpenMesh; no engine dependency.
#include <Eigen/Dense>
#include <cstdint>

#include "base/tri_mesh.h"

namespace furrow {

struct WrinkleParams {
  double wavelength = 0.8;        // crest spacing (model units, cm) for an average subject
  double depth = 0.12;            // furrow depth at saturating compression (cm)
  double strain_threshold = 0.03; // compression below this makes no wrinkles
  double strain_saturation = 0.12;  // compression scale at which depth saturates
  double sharpness = 2.5;         // profile exponent: larger gives narrower furrows
  double subject_variation = 0.3; // relative spread of wavelength, depth, sharpness across subjects
  double fine_detail = 0.0003;    // amplitude of the static fine detail (cm)
  double fine_detail_size = 0.5;  // feature size of the fine detail (cm)
  int smoothing_iterations = 3;   // smoothing of the strain field over vertex neighbours
  uint64_t seed = 1;              // for the irregularity of furrows and the fine detail
};

// How one subject's skin wrinkles, relative to the average (1 = average).
struct SubjectTraits {
  double wavelength = 1, depth = 1, sharpness = 1;
  uint64_t seed = 0;  // subject-specific pattern seed
};

// Deterministic traits from an identity vector: smooth functions of the
// weights, so similar subjects wrinkle similarly.
SubjectTraits subject_traits(const Eigen::VectorXd& identity_weights, double variation);

struct WrinkleFields {
  Eigen::VectorXd compression;   // per vertex, 0 = none
  Eigen::MatrixX3d direction;    // per vertex, unit compression direction (neutral frame)
  Eigen::VectorXd phase;         // per vertex
};

// Per-vertex displacement along the expression face's normal. Positions are
// V × 3. `fields`, when given, receives the intermediate fields.
Eigen::VectorXd strain_wrinkles(const TriMesh& topology, const Eigen::MatrixX3d& neutral_positions,
                                const Eigen::MatrixX3d& expression_positions, const WrinkleParams& params,
                                const SubjectTraits& traits = {}, WrinkleFields* fields = nullptr);

// Per-vertex compression and direction alone (used by tests and figures).
WrinkleFields compression_field(const TriMesh& topology, const Eigen::MatrixX3d& neutral_positions,
                                const Eigen::MatrixX3d& expression_positions, int smoothing_iterations);

// Positions moved along their vertex normals by per-vertex displacement.
Eigen::MatrixX3d displace_along_normals(const TriMesh& topology, const Eigen::MatrixX3d& positions,
                                        const Eigen::VectorXd& displacement);

}  // namespace furrow
