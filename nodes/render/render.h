#pragma once
// A small CPU renderer for meshes: z-buffer rasterization, smooth (Phong)
// shading with per-vertex normals, a camera that frames the mesh or is given,
// and an optional colour map of a per-vertex scalar. Every figure reuses it.
// Plain OpenMesh/Eigen/OpenCV; no engine dependency.
#include <Eigen/Dense>
#include <opencv2/core.hpp>
#include <optional>

#include "graph/types/tri_mesh.h"

namespace furrow {

struct Camera {
  Eigen::Vector3d eye{0, 0, 60}, target{0, 0, 0}, up{0, 1, 0};
  double fov_degrees = 20;  // vertical field of view; 0 = orthographic
  double ortho_height = 25;  // visible height in scene units when orthographic
};

// A camera looking at the mesh's bounding box from direction `view`
// (from the target toward the eye), far enough that the box fits.
Camera frame_mesh(const TriMesh& mesh, const Eigen::Vector3d& view = {0, 0, 1}, double fov_degrees = 20,
                  double margin = 1.08);

enum class ColorMap { Diverging, Sequential };

struct RenderOptions {
  int width = 512, height = 512;
  std::optional<Camera> camera;                 // default: frame_mesh(mesh)
  Eigen::Vector3d light_direction{0.35, 0.45, 1};  // toward the light, in camera space
  Eigen::Vector3d base_color{0.86, 0.74, 0.66};   // skin
  Eigen::Vector3d background{1, 1, 1};
  double specular = 0.12;
  int supersample = 2;                           // per axis, for anti-aliasing
  // Colour map of a per-vertex scalar (length = vertex count).
  const Eigen::VectorXd* scalar = nullptr;
  ColorMap color_map = ColorMap::Diverging;
  // Scalar range; unset: symmetric about 0 (diverging) or min..max (sequential).
  std::optional<double> scalar_min, scalar_max;
  double shading_with_colors = 0.6;  // how much shading darkens the colour map
};

// Returns an 8-bit BGR image (OpenCV's channel order).
cv::Mat render_mesh(const TriMesh& mesh, const RenderOptions& options = {});

// Colour of a scalar under a map, components in [0,1] (RGB).
Eigen::Vector3d map_color(double t, ColorMap map);

// Several images side by side (same height), with a gap.
cv::Mat hconcat_images(const std::vector<cv::Mat>& images, int gap = 4);

}  // namespace furrow
