#pragma once
// A tangent-space normal map of a displacement map on a mesh's UV layout:
// what an engine's wrinkle normal map is. Per texel, the displacement's
// gradient along the surface, from its UV differences and the size of the
// UV triangle under the texel in the mesh (world units per unit of u and v),
// gives n = normalize(−∂h/∂t, −∂h/∂b, 1) in the frame of the tangent t
// (along +u), the bitangent b (along +v) and the normal: glTF's (OpenGL's,
// +y up) convention, encoded (n + 1) / 2.
//
//   UvRaster r = rasterize_uv(mesh, 512, 512);
//   std::vector<float> rgb = tangent_normal_map(mesh, r, displacement);  // 3 per texel, 0..1
//
// Plain Eigen/OpenMesh; no engine dependency.
#include <vector>

#include "base/geometry/tri_mesh.h"
#include "nodes/stages/tensorize/uv_map.h"

namespace furrow {

// `displacement`: H×W row-major (row 0 is v = 1), in mesh units along the
// normal. Texels no triangle covers get the flat normal (0.5, 0.5, 1).
std::vector<float> tangent_normal_map(const TriMesh& mesh, const UvRaster& raster, const std::vector<float>& displacement);

}  // namespace furrow
