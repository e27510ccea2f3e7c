#pragma once
// Adaptive Loop subdivision (the paper's section 6.3, Fig. 7): refine the
// triangles that carry wrinkles, level by level, keeping the mesh
// conforming with red-green closure (a triangle with two split edges is
// split fully; one with a single split edge is halved, a "green" pair that
// is merged back before the next level, so slivers do not pile up).
//
// The result is a topology plus two stencils from the input's vertices, so
// one decision serves every frame of an animation (same topology on every
// frame, as the paper requires):
//
//   AdaptiveLoopOptions o;  o.epsilon = 0.01;  o.levels = 2;
//   SubdivisionPlan plan = plan_adaptive_loop(F, corner_uv, displacement_per_frame, o);
//   Eigen::MatrixXd frame_t = plan.loop * positions_t;      // Loop's rules
//   Eigen::MatrixXd data_t  = plan.linear * per_vertex_data; // linear interpolation
//
// Positions: new edge vertices by Loop's edge mask (3/8, 3/8, 1/8, 1/8;
// midpoint on a boundary), old vertices by Loop's vertex mask where every
// triangle around them is refined, unmoved elsewhere (so the unrefined part
// keeps its shape exactly). Input vertices keep their indices (new ones
// come after them), so landmarks and markers stay valid. Plain Eigen; no
// engine dependency.
#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <string>
#include <vector>

namespace furrow {

// The defaults are mesh.subdivide's and the graphs': 0.02 mm of wrinkle
// displacement in cm-unit faces, two levels, the "max" rule.
struct AdaptiveLoopOptions {
  double epsilon = 0.002;     // wrinkle displacement threshold (model units)
  // "max": a triangle is refined where |d| > ε at any of its vertices (the
  // paper's formula, max(d_1, d_2, d_3) > ε); "all": at all three (the
  // paper's wording, "all the three ... larger than a threshold").
  std::string rule = "max";
  int levels = 2;             // refinement levels (each at most halves edges)
};

struct SubdivisionPlan {
  Eigen::MatrixX3i F;                  // the conforming refined triangles
  Eigen::MatrixXd corner_uv;           // F.rows() × 6 (u0 v0 u1 v1 u2 v2); empty when no UVs were given
  Eigen::SparseMatrix<double> loop;    // refined vertices × input vertices, Loop's rules
  Eigen::SparseMatrix<double> linear;  // same shape, linear interpolation (for per-vertex data)
  std::vector<int> refined_per_level;  // triangles split into four at each level (flagged + closure)
  std::vector<int> flagged_per_level;  // of those, flagged by the rule (the rest: closure)
  int input_faces = 0;
  int vertices() const { return int(loop.rows()); }
};

// `displacement` holds one column per frame (one column for a single mesh),
// one row per vertex: the wrinkle displacement deciding what is refined, the
// decision being the union over frames. `corner_uv` is F.rows() × 6 or
// empty. Throws std::invalid_argument for sizes, indices, ε < 0, levels < 0
// or an unknown rule; for a non-manifold edge (three triangles) naming it.
SubdivisionPlan plan_adaptive_loop(const Eigen::MatrixX3i& F, const Eigen::MatrixXd& corner_uv,
                                   const Eigen::MatrixXd& displacement, const AdaptiveLoopOptions& options);

}  // namespace furrow
