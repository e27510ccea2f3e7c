#pragma once
// A mesh's connected pieces (vertices joined by triangles), and the part of
// a mesh on some of its vertices. Scans and game heads come in several: the
// skin, and beside it eyeballs, teeth, a tongue, a mouth interior, lashes.
// A registration or deformation solve has nothing to hold such a piece by
// (no marker on it, no match for it on the other face), so the stages work
// on the face piece and carry the rest (piece_motion.h).
//
//   MeshPieces p = mesh_pieces(F, V);                 // p.vertices[k]: piece k's vertices
//   MeshPart face = mesh_part(F, V, uv, p.vertices[0]);  // face.source[i]: vertex i's index in the whole
// Plain Eigen.
#include <Eigen/Dense>
#include <vector>

namespace furrow {

struct MeshPieces {
  std::vector<int> piece_of;               // per vertex (a vertex no triangle uses is a piece of its own)
  std::vector<std::vector<int>> vertices;  // per piece, ascending; pieces ordered by their lowest vertex
  std::vector<int> triangles;              // per piece
  std::vector<double> area;                // per piece, the mesh's units squared
};

MeshPieces mesh_pieces(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V);

// The triangles whose three corners are all in `vertices` (ascending
// indices of the whole), renumbered, with their per-corner UVs (F × 6, or
// empty) and each kept vertex's index in the whole.
struct MeshPart {
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d V;
  Eigen::MatrixXd corner_uv;
  std::vector<int> source;
};

MeshPart mesh_part(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const Eigen::MatrixXd& corner_uv,
                   const std::vector<int>& vertices);

}  // namespace furrow
