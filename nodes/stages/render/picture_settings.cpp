#include "nodes/stages/render/picture_settings.h"

#include <stdexcept>

namespace furrow {

Eigen::Vector3d view_direction(const std::string& view) {
  // Slightly off-axis side and top views, so the far cheek or the brow
  // ridge does not sit exactly edge-on.
  if (view == "front") return {0, 0, 1};
  if (view == "left") return {1, 0, 0.05};
  if (view == "right") return {-1, 0, 0.05};
  if (view == "three_quarter") return {0.6, 0.1, 0.8};
  if (view == "top") return {0, 1, 0.3};
  throw std::invalid_argument("unknown view '" + view + "' (front, left, right, three_quarter, top)");
}

RenderOptions picture_options(const PictureSettings& s, const TriMesh& frame_on, const Eigen::Matrix3d& facing) {
  RenderOptions o;
  o.width = s.width, o.height = s.height;
  if (s.material != "clay" && s.material != "skin") throw std::invalid_argument("unknown material '" + s.material + "' (clay, skin)");
  o.material = s.material == "clay" ? Material::Clay : Material::Skin;
  // margin 1.05 / zoom: the framed mesh fills the picture with 5 % to spare.
  o.camera = frame_mesh(frame_on, view_direction(s.view), s.fov, 1.05 / s.zoom, double(o.width) / o.height, facing);
  if (s.color_map != "diverging" && s.color_map != "sequential")
    throw std::invalid_argument("unknown colour map '" + s.color_map + "' (diverging, sequential)");
  if (!s.property.empty()) {
    o.color_map = s.color_map == "diverging" ? ColorMap::Diverging : ColorMap::Sequential;
    if (s.range > 0) {
      o.scalar_min = o.color_map == ColorMap::Diverging ? -s.range : 0.0;
      o.scalar_max = s.range;
    }
  }
  return o;
}

}  // namespace furrow
