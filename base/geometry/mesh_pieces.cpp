#include "base/geometry/mesh_pieces.h"

#include <numeric>
#include <stdexcept>

namespace furrow {

namespace {

int root(std::vector<int>& parent, int v) {
  while (parent[size_t(v)] != v) v = parent[size_t(v)] = parent[size_t(parent[size_t(v)])];
  return v;
}

}  // namespace

MeshPieces mesh_pieces(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V) {
  const int nv = int(V.rows());
  if (F.size() && (F.minCoeff() < 0 || F.maxCoeff() >= nv))
    throw std::invalid_argument("mesh_pieces: a triangle names a vertex outside the mesh");
  std::vector<int> parent(static_cast<size_t>(nv));
  std::iota(parent.begin(), parent.end(), 0);
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    for (int c = 1; c < 3; ++c) {
      const int a = root(parent, F(t, 0)), b = root(parent, F(t, c));
      if (a != b) parent[size_t(std::max(a, b))] = std::min(a, b);  // the lowest vertex is the root
    }
  MeshPieces p;
  p.piece_of.assign(size_t(nv), -1);
  std::vector<int> piece_of_root(size_t(nv), -1);
  for (int v = 0; v < nv; ++v) {
    const int r = root(parent, v);
    if (piece_of_root[size_t(r)] < 0) {
      piece_of_root[size_t(r)] = int(p.vertices.size());
      p.vertices.emplace_back();
    }
    p.piece_of[size_t(v)] = piece_of_root[size_t(r)];
    p.vertices[size_t(p.piece_of[size_t(v)])].push_back(v);
  }
  p.triangles.assign(p.vertices.size(), 0);
  p.area.assign(p.vertices.size(), 0.0);
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    const int k = p.piece_of[size_t(F(t, 0))];
    const Eigen::Vector3d a = V.row(F(t, 0)), b = V.row(F(t, 1)), c = V.row(F(t, 2));
    p.triangles[size_t(k)] += 1;
    p.area[size_t(k)] += 0.5 * (b - a).cross(c - a).norm();
  }
  return p;
}

MeshPart mesh_part(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const Eigen::MatrixXd& corner_uv,
                   const std::vector<int>& vertices) {
  if (corner_uv.size() && (corner_uv.rows() != F.rows() || corner_uv.cols() != 6))
    throw std::invalid_argument("mesh_part: the corner UVs are not F x 6");
  std::vector<int> index(size_t(V.rows()), -1);
  MeshPart part;
  part.source = vertices;
  part.V.resize(Eigen::Index(vertices.size()), 3);
  for (size_t i = 0; i < vertices.size(); ++i) {
    if (vertices[i] < 0 || vertices[i] >= V.rows() || (i && vertices[i] <= vertices[i - 1]))
      throw std::invalid_argument("mesh_part: the vertices are not ascending indices of the mesh");
    index[size_t(vertices[i])] = int(i);
    part.V.row(Eigen::Index(i)) = V.row(vertices[i]);
  }
  std::vector<Eigen::Index> kept;
  for (Eigen::Index t = 0; t < F.rows(); ++t)
    if (index[size_t(F(t, 0))] >= 0 && index[size_t(F(t, 1))] >= 0 && index[size_t(F(t, 2))] >= 0) kept.push_back(t);
  part.F.resize(Eigen::Index(kept.size()), 3);
  if (corner_uv.size()) part.corner_uv.resize(Eigen::Index(kept.size()), 6);
  for (size_t k = 0; k < kept.size(); ++k) {
    for (int c = 0; c < 3; ++c) part.F(Eigen::Index(k), c) = index[size_t(F(kept[k], c))];
    if (corner_uv.size()) part.corner_uv.row(Eigen::Index(k)) = corner_uv.row(kept[k]);
  }
  return part;
}

}  // namespace furrow
