#include "nodes/stages/tensorize/static_skin.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "base/geometry/mesh_arrays.h"
#include "base/geometry/surface_strain.h"
#include "nodes/stages/tensorize/uv_map.h"

namespace furrow {

Eigen::VectorXd static_skin_gate(const Eigen::VectorXd& strain, const StaticSkinOptions& o) {
  if (!(o.strain_from >= 0) || !(o.strain_to >= 0) || (o.strain_to > 0 && o.strain_to < o.strain_from))
    throw std::invalid_argument("static skin: the strain bounds must satisfy 0 <= strain_from <= strain_to, or strain_to 0 (got " +
                                std::to_string(o.strain_from) + ", " + std::to_string(o.strain_to) + ")");
  Eigen::VectorXd g(strain.size());
  const double span = o.strain_to - o.strain_from;
  for (Eigen::Index v = 0; v < g.size(); ++v) {
    if (o.strain_to <= 0 || span <= 0) {  // strain_to 0: the frame's map everywhere
      g[v] = strain[v] >= o.strain_to ? 1 : 0;
      continue;
    }
    const double t = std::clamp((strain[v] - o.strain_from) / span, 0.0, 1.0);
    g[v] = t * t * (3 - 2 * t);
  }
  return g;
}

StaticSkin keep_static_skin(const TriMesh& neutral_face, const Eigen::MatrixX3d& frame_positions, const std::vector<float>& map,
                            const std::vector<float>& neutral_map, int height, int width, const StaticSkinOptions& options) {
  const size_t texels = size_t(height) * size_t(width);
  if (map.size() != texels || neutral_map.size() != texels)
    throw std::invalid_argument("static skin: the maps have " + std::to_string(map.size()) + " and " + std::to_string(neutral_map.size()) +
                                " texels, " + std::to_string(height) + "×" + std::to_string(width) + " expected");
  if (size_t(frame_positions.rows()) != neutral_face.n_vertices())
    throw std::invalid_argument("static skin: the frame's face has " + std::to_string(frame_positions.rows()) + " vertices, the neutral " +
                                std::to_string(neutral_face.n_vertices()));
  StaticSkin s;
  s.strain = vertex_strain(triangles_of(neutral_face), positions_of(neutral_face), frame_positions);
  const UvRaster raster = rasterize_uv(neutral_face, height, width);
  s.gate = values_to_map(raster, static_skin_gate(s.strain, options));
  const std::vector<float> reached = values_to_map(raster, Eigen::VectorXd::Ones(s.strain.size()));
  s.map.resize(texels);
  for (size_t t = 0; t < texels; ++t) {
    if (reached[t] < 0.5f) s.gate[t] = 1;  // outside the islands and their padding: the frame's own
    s.map[t] = neutral_map[t] + s.gate[t] * (map[t] - neutral_map[t]);
  }
  return s;
}

}  // namespace furrow
