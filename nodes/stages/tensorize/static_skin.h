#pragma once
// Static skin stays static: an expression's wrinkle map takes the subject's
// neutral map wherever the coarse face does not deform. Skin forms or
// flattens wrinkles only where it is compressed or stretched; a predicted
// map (the WEN's, through the VAE's decoder) also changes the fine texture
// elsewhere with the expression, because a small move in latent space moves
// every texel a little (on the demo's reference 11-13% of the wrinkles' RMS
// where the truth has 2-6%), which shows as shimmer where nothing moves.
//
// Per vertex of the model's topology the strain between the neutral and
// the frame's coarse faces (base/geometry/surface_strain.h) gives a gate, 0 below
// `strain_from`, 1 above `strain_to`, smooth between; in the map's UV
// layout the result is neutral + gate · (map − neutral). Texels no triangle
// reaches keep the frame's map.
//
//   StaticSkinOptions o;                            // 0.5% .. 2% strain
//   StaticSkin s = keep_static_skin(neutral_face, frame_positions, map, neutral_map, H, W, o);
//   s.map;                                          // H×W row-major, as map
//
// Plain Eigen/OpenMesh; no engine dependency.
#include <Eigen/Dense>
#include <vector>

#include "base/geometry/tri_mesh.h"

namespace furrow {

struct StaticSkinOptions {
  double strain_from = 0.005;  // strain at and below which the neutral's map is kept
  double strain_to = 0.02;     // strain at and above which the frame's own map is kept (0: everywhere)
};

struct StaticSkin {
  std::vector<float> map;   // H·W, row-major
  std::vector<float> gate;  // H·W: 0 the neutral's texel, 1 the frame's
  Eigen::VectorXd strain;   // per vertex
};

// The gate for per-vertex strain: smoothstep from `strain_from` to `strain_to`.
Eigen::VectorXd static_skin_gate(const Eigen::VectorXd& strain, const StaticSkinOptions& options);

// `neutral_face`: the neutral coarse face on the maps' topology, with UVs;
// `frame_positions`: the frame's coarse face on it (V × 3); `map` and
// `neutral_map`: H·W each. Throws std::invalid_argument for sizes that do
// not match or strain_from > strain_to or a negative strain bound.
StaticSkin keep_static_skin(const TriMesh& neutral_face, const Eigen::MatrixX3d& frame_positions, const std::vector<float>& map,
                            const std::vector<float>& neutral_map, int height, int width, const StaticSkinOptions& options);

}  // namespace furrow
