#pragma once
// A picture as a user asks for it by name (render.mesh's params, and what a
// figure script would set): picture_options turns it into RenderOptions,
// the camera framed on `frame_on` (the mesh itself, or one neutral for all
// of an animation's frames). The scalar and the bump map's values stay the
// caller's to point at.
//
//   PictureSettings s;
//   s.view = "three_quarter", s.property = "displacement", s.range = 0.1;
//   RenderOptions o = picture_options(s, mesh);
//   o.scalar = &values;  // the property's values, one per vertex
//   cv::Mat bgr = render_mesh(mesh, o);
#include <Eigen/Dense>
#include <string>

#include "nodes/stages/render/render.h"

namespace furrow {

struct PictureSettings {
  int width = 820, height = 1024;
  std::string material = "clay";        // clay | skin
  double map_scale = 1;                 // multiplies a bump map's values
  std::string view = "front";           // front | left | right | three_quarter | top
  double fov = 20;                      // vertical field of view, degrees (0: orthographic)
  double zoom = 1;                      // magnification about the mesh's centre
  std::string property;                 // per-vertex scalar to colour-map ('' for none)
  std::string color_map = "diverging";  // diverging | sequential
  double range = 0;                     // ±range (diverging) or 0..range (sequential); 0: automatic
};
// Throws std::invalid_argument naming an unknown material, view or colour map.
// `facing`: the face's frame in the mesh's coordinates (frame_mesh's).
RenderOptions picture_options(const PictureSettings& settings, const TriMesh& frame_on,
                              const Eigen::Matrix3d& facing = Eigen::Matrix3d::Identity());
// The direction (target toward eye) a named view looks from.
Eigen::Vector3d view_direction(const std::string& view);

}  // namespace furrow
