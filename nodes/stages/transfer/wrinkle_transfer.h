#pragma once
// Wrinkle transfer (the paper's section 6.3, Eq. 14 and 15): the wrinkles
// the reference carries (Ŝ_e → Ŝ_{e+w}) move onto a target of another
// topology (T'_e → T'_{e+w}) as per-triangle transforms.
//
// The paper deforms T'_e into Ŝ_e and into Ŝ_{e+w} for every frame. Here the
// target's (subdivided) neutral T'_n is registered onto the reference's
// neutral Ŝ_n once, as surface points of the reference mesh; every frame
// then finds T̂'_e and T̂'_{e+w} by placing those points on Ŝ_e and Ŝ_{e+w}
// (same reference mesh), which is cheaper and the same from frame to frame.
// The solve runs on T'_n as the rest mesh, so one factorization serves the
// whole animation: triangle i is asked to take the wrinkle transform
// M'_s,i = T̂'_e → T̂'_{e+w} composed with its own T'_n → T'_e.
//
//   WrinkleTransfer wt(target_F, target_neutral, reference_F, reference_neutral, markers);
//   TriangleTransforms prev;
//   for each frame: x = wt.frame(target_e, ref_e, ref_e_wrinkled, prev, 0.2, &prev);
//
// Plain Eigen; no engine dependency.
#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <utility>
#include <vector>

#include "nodes/stages/registration/nonrigid_icp.h"
#include "base/geometry/surface_locator.h"
#include "nodes/stages/transfer/deformation_transfer.h"

namespace furrow {

struct WrinkleComparison {
  double error_sq = 0;      // Σ (target − reference)² over the samples
  double reference_sq = 0;  // Σ reference²
  double cross = 0;         // Σ target · reference
  double samples = 0;       // reference vertices compared
  WrinkleComparison& operator+=(const WrinkleComparison& o);
  double error_rms() const;
  double reference_rms() const;
  double kept() const;      // least-squares slope of target on reference: 1 keeps the depth
};

// Eq. 15's temporal weight as the paper sets it ("we experimentally set the
// weight λ = 0.2").
constexpr double kPaperTemporalLambda = 0.2;

// keep_reference_low_frequencies' length as transfer.wrinkles sets it (cm for
// the bundled models): ICT's eyelids land where the reference's maps hold
// millimetres of fitting residual; at 1 cm 0.32% of its triangles flip, at
// 5 mm 0.35% (without: 0.27%), though 5 mm keeps more of ICT's depth (0.56
// against 0.52): the offset is removed alike.
constexpr double kReferenceLowFrequencyLength = 1.0;

class WrinkleTransfer {
 public:
  // `markers`: (target vertex, reference vertex) pairs for registering the
  // target's neutral onto the reference's.
  WrinkleTransfer(const Eigen::MatrixX3i& target_F, const Eigen::MatrixX3d& target_neutral, const Eigen::MatrixX3i& reference_F,
                  const Eigen::MatrixX3d& reference_neutral, const std::vector<std::pair<int, int>>& markers,
                  const NonRigidIcpOptions& registration = {});
  ~WrinkleTransfer();

  // T'_{e+w} for one frame: the target's expression shape (T'_e), the
  // reference's coarse (Ŝ_e) and wrinkled (Ŝ_{e+w}) shapes. With `previous`
  // (the last frame's realised wrinkle transforms, empty for the first) and
  // λ > 0, Eq. 15; λ = 0 is Eq. 14 (and so is an empty `previous`). `realised`, when given, receives this
  // frame's wrinkle transforms (result relative to T'_e) for the next call.
  // `anchors`, when given, replace the registration's for this frame (a
  // per-frame registration: jittered_anchors).
  Eigen::MatrixX3d frame(const Eigen::MatrixX3d& target_expression, const Eigen::MatrixX3d& reference_coarse,
                         const Eigen::MatrixX3d& reference_wrinkled, const TriangleTransforms& previous = {}, double lambda = kPaperTemporalLambda,
                         TriangleTransforms* realised = nullptr, const std::vector<SurfacePoint>* anchors = nullptr) const;

  // Solved as Sumner's least squares, a transform field that no mesh can
  // take on exactly leaves its residual where it is cheapest: spread thin
  // over the whole face, a broad offset of the displacement (the squint's
  // upper face raised, the smile's chin sunk) that the reference does not
  // have. With a length ℓ > 0 (reference units), frame() replaces the
  // result's displacement below that scale (SurfaceLowPass, along the target
  // frame's normals) with the reference's own there (reference_wrinkle()):
  // the wrinkles stay Eq. 14's, the broad shape is the reference's. 0 (the
  // default): Eq. 14 and 15 alone. Throws std::invalid_argument for ℓ < 0.
  void keep_reference_low_frequencies(double length);
  double reference_low_frequency_length() const;

  // The reference's wrinkle at each target vertex: Ŝ_{e+w} − Ŝ_e at the
  // vertex's point on the reference, along the reference's normal there, in
  // target units and oriented as the target's normals; 0 where the
  // reference says nothing (past its border or along it). `anchors` as in frame().
  Eigen::VectorXd reference_wrinkle(const Eigen::MatrixX3d& reference_coarse, const Eigen::MatrixX3d& reference_wrinkled,
                                    const std::vector<SurfacePoint>* anchors = nullptr) const;

  // The target's points on the reference as a per-frame registration would
  // leave them (the paper registers every frame, and trackers err smoothly
  // from frame to frame): each moved along the reference surface by a
  // smooth random field of RMS `sigma` (reference units), drawn from
  // `seed`, and put back on the surface. sigma 0: the registration's own.
  std::vector<SurfacePoint> jittered_anchors(double sigma, uint64_t seed) const;

  // The target's wrinkle (a displacement per target vertex along its
  // normals, as frame()'s result has it), interpolated linearly over the
  // target's triangles at the reference's vertices, against the
  // reference's own wrinkle there (Ŝ_{e+w} − Ŝ_e along Ŝ_e's normals, in
  // target units): how much of the wrinkles a target's resolution keeps
  // (Fig. 7). Reference vertices the target does not cover are left out.
  WrinkleComparison compare_on_reference(const Eigen::VectorXd& target_wrinkle, const Eigen::MatrixX3d& reference_coarse,
                                         const Eigen::MatrixX3d& reference_wrinkled) const;

  const RegistrationReport& registration() const;
  // The target's neutral vertices as points of the reference surface, on a
  // reference shape (T̂' for that shape).
  Eigen::MatrixX3d on_reference(const Eigen::MatrixX3d& reference_shape) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow
