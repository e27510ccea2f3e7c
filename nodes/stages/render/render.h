#pragma once
// A small CPU renderer for meshes: z-buffer rasterization, smooth (Phong)
// shading with per-vertex normals, a camera that frames the mesh or is given,
// an optional colour map of a per-vertex scalar, and bump mapping from a UV
// displacement map. Every figure reuses it.
// Plain OpenMesh/Eigen/OpenCV; no engine dependency.
#include <Eigen/Dense>
#include <opencv2/core.hpp>
#include <optional>

#include "base/geometry/tri_mesh.h"

namespace furrow {

struct Camera {
  Eigen::Vector3d eye{0, 0, 60}, target{0, 0, 0}, up{0, 1, 0};
  double fov_degrees = 20;  // vertical field of view; 0 = orthographic
  double ortho_height = 25;  // visible height in scene units when orthographic
};

// A camera looking at the mesh from direction `view` (from the target
// toward the eye), as close as lets the mesh's extent across the view fill
// an image of `aspect` = width / height, times `margin`. `view` and the
// camera's up are in `facing`'s frame (columns: the face's right, up and
// front in the mesh's coordinates, base/geometry/face_facing.h): a mesh written z-up
// is seen upright from its face's front.
Camera frame_mesh(const TriMesh& mesh, const Eigen::Vector3d& view = {0, 0, 1}, double fov_degrees = 20,
                  double margin = 1.08, double aspect = 1, const Eigen::Matrix3d& facing = Eigen::Matrix3d::Identity());

enum class ColorMap { Diverging, Sequential };

// Skin: a warm base colour and one light. Clay: the neutral grey of the
// paper's figures, a key light from the upper left that rakes across the
// forehead and cheeks (what makes a furrow's walls read), a dim fill from
// the right and little specular.
enum class Material { Skin, Clay };

// A displacement map over the mesh's UVs (row 0 at v = 1, texel centres at
// (c + 0.5)/W, as the tensorization writes them), in the mesh's units along
// the normal. The renderer bends each pixel's normal by the map's surface
// gradient (bump mapping): a coarse mesh shows the map's furrows at the
// map's resolution, not the mesh's.
struct BumpMap {
  const float* values = nullptr;  // height × width, row-major
  int height = 0, width = 0;
  double scale = 1;               // multiplies the values
};

struct RenderOptions {
  int width = 512, height = 512;
  std::optional<Camera> camera;                 // default: frame_mesh(mesh)
  Eigen::Vector3d light_direction{0.35, 0.45, 1};  // toward the light, in camera space
  Material material = Material::Skin;
  Eigen::Vector3d base_color{0.86, 0.74, 0.66};   // skin (clay: its own grey)
  Eigen::Vector3d background{1, 1, 1};
  double specular = 0.12;
  int supersample = 2;                           // per axis, for anti-aliasing
  // Colour map of a per-vertex scalar (length = vertex count).
  const Eigen::VectorXd* scalar = nullptr;
  ColorMap color_map = ColorMap::Diverging;
  // Scalar range; unset: symmetric about 0 (diverging) or min..max (sequential).
  std::optional<double> scalar_min, scalar_max;
  // Or colours given per vertex (V × 3 RGB in [0, 1], e.g. face regions),
  // shaded as the colour map is; a scalar wins when both are set.
  const Eigen::MatrixX3d* vertex_rgb = nullptr;
  double shading_with_colors = 0.6;  // how much shading darkens the colour map
  std::optional<BumpMap> bump;       // needs the mesh's UVs
};

// Returns an 8-bit BGR image (OpenCV's channel order).
cv::Mat render_mesh(const TriMesh& mesh, const RenderOptions& options = {});


// Colour of a scalar under a map, components in [0,1] (RGB).
Eigen::Vector3d map_color(double t, ColorMap map);

// Several images side by side (same height), with a gap.
cv::Mat hconcat_images(const std::vector<cv::Mat>& images, int gap = 4);

}  // namespace furrow
