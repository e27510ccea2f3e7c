#pragma once
// Giving the reference face a target's expression (the paper's section 6.1,
// Fig. 5), three ways:
//
// - extended (the paper's Eq. 11): the reference neutral S_n registered
//   onto the target's neutral T_n (S̃_n) and carried onto its expression
//   T_e (S̃_e, registered_expression() below: the same points, so the pair
//   differs by the expression alone); the per-triangle transforms
//   S̃_n → S̃_e applied one to one to S_n's own triangles;
// - original (Sumner & Popović 2004): the transforms T_n → T_e of the
//   target's triangles, given to the reference's through Sumner's own
//   triangle correspondence (sumner_correspondence.h: many-to-many, both
//   ways, thresholded);
// - nearest_centroid: the same transforms through a cheaper
//   correspondence, each reference triangle the one target triangle whose
//   centroid is nearest once S_n is registered onto T_n (normals within
//   90°). Not Sumner's; kept as a baseline.
//
// All solve on the reference's rest mesh (a DeformationTransfer for S_n,
// built once per correspondence). Deformation transfer fixes the shape up
// to a translation; it is set so the mean displacement equals the
// registered pair's S̃_e − S̃_n (zero when T_e = T_n). Plain Eigen; no
// engine dependency.
#include <Eigen/Dense>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "nodes/stages/registration/nonrigid_icp.h"
#include "base/geometry/surface_locator.h"
#include "nodes/stages/transfer/deformation_transfer.h"

namespace furrow {

struct MeshArrays {
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d V;
};

// S̃_e from S̃_n: every registered vertex moves with the affine map T_n → T_e
// (Sumner's frame, normal included) of the target triangle closest to it on
// T_n. A vertex on T_n's surface lands on the same surface point of T_e; one
// floating off T_n (NICP leaves vertices beyond the target's border to the
// stiffness term) keeps its offset, turned and stretched with that
// triangle. So S̃_n → S̃_e holds the expression and nothing else: with
// T_e = T_n it is the identity.
Eigen::MatrixX3d registered_expression(const MeshArrays& target_neutral, const Eigen::MatrixX3d& target_expression,
                                       const Eigen::MatrixX3d& registered_neutral);
// The same with each registered vertex's closest point on T_n given (they
// do not change with the expression: closest_on() finds them once).
// `reach`: a vertex farther than this from T_n follows its motion less and
// less (smoothly), not at all beyond 3 × reach, so the back of a whole head
// does not swing on the lever of a border triangle's turn; infinite: every
// vertex follows (ExpressionTransfer uses a tenth of T_n's size).
std::vector<SurfacePoint> closest_on(const MeshArrays& target_neutral, const Eigen::MatrixX3d& registered_neutral);
Eigen::MatrixX3d registered_expression(const MeshArrays& target_neutral, const Eigen::MatrixX3d& target_expression,
                                       const Eigen::MatrixX3d& registered_neutral, const std::vector<SurfacePoint>& closest,
                                       double reach = std::numeric_limits<double>::infinity());

struct TransferredExpression {
  Eigen::MatrixX3d positions;  // S_e: the reference's topology and identity, the target's expression
  // Reference triangles given the identity transform: degenerate in S̃_n
  // (extended), or named by no correspondence pair (original).
  int identity_triangles = 0;
};

// S_e by the extended scheme from S̃_n and S̃_e (the reference's topology).
TransferredExpression extended_transfer(const DeformationTransfer& reference, const MeshArrays& reference_neutral,
                                        const Eigen::MatrixX3d& registered_neutral, const Eigen::MatrixX3d& registered_expression);

// (reference triangle, target triangle) pairs: which target transforms each
// reference triangle should take on.
using TrianglePairs = std::vector<std::pair<int, int>>;

// The nearest_centroid correspondence: one pair per reference triangle.
TrianglePairs nearest_centroid_correspondence(const Eigen::MatrixX3i& reference_F, const Eigen::MatrixX3d& registered_neutral,
                                              const MeshArrays& target_neutral);

// Per reference triangle, how many pairs name it (the weight
// DeformationTransfer needs; 1 for a triangle no pair names, which then
// takes the identity).
Eigen::VectorXd correspondence_weights(const TrianglePairs& pairs, int reference_triangles);

// S_e through a correspondence: each reference triangle takes the mean of
// its target triangles' T_n → T_e transforms (with weight = their count this
// is Sumner's least squares over all pairs). `reference` must be built with
// correspondence_weights(pairs).
TransferredExpression correspondence_transfer(const DeformationTransfer& reference, const MeshArrays& reference_neutral,
                                              const MeshArrays& target_neutral, const Eigen::MatrixX3d& target_expression,
                                              const TrianglePairs& pairs, const Eigen::MatrixX3d& registered_neutral,
                                              const Eigen::MatrixX3d& registered_expression);

// The three schemes for any number of expressions of one target: the
// registration (unless given), the correspondence and the factorization
// are done once, in the constructor; transfer() is one solve per
// expression, safe to call from several threads at once.
//
//   ExpressionTransfer et(S, Tn, ExpressionScheme::extended, markers);
//   for (const auto& Te : frames) Se.push_back(et.transfer(Te).positions);
enum class ExpressionScheme { extended, original, nearest_centroid };

// "extended", "original" or "nearest_centroid"; throws std::invalid_argument otherwise.
ExpressionScheme expression_scheme(const std::string& name);

class ExpressionTransfer {
 public:
  // `markers`: (reference vertex, target vertex) pairs, for the
  // registration and Sumner's correspondence. `registered_neutral`: S̃_n
  // when the caller registered already (empty: registered here).
  ExpressionTransfer(MeshArrays reference, MeshArrays target_neutral, ExpressionScheme scheme,
                     const std::vector<std::pair<int, int>>& markers, Eigen::MatrixX3d registered_neutral = {});

  // S_e for one target expression (T_n's topology; throws
  // std::invalid_argument for another vertex count).
  TransferredExpression transfer(const Eigen::MatrixX3d& target_expression) const;

  const MeshArrays& reference() const { return reference_; }
  // The registration's report, when the constructor registered.
  const std::optional<RegistrationReport>& registration() const { return report_; }
  // Correspondence pairs (original, nearest_centroid); 0 for extended.
  size_t correspondence_pairs() const { return pairs_.size(); }

 private:
  MeshArrays reference_, target_neutral_;
  ExpressionScheme scheme_;
  std::optional<RegistrationReport> report_;  // before registered_neutral_: its initializer sets it
  Eigen::MatrixX3d registered_neutral_;
  std::vector<SurfacePoint> closest_;  // S̃_n's vertices on T_n
  TrianglePairs pairs_;
  DeformationTransfer solver_;
};

}  // namespace furrow
