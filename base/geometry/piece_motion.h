#pragma once
// Pieces that are not the face (eyeballs, teeth, a mouth interior) carried
// rigidly with the part of the face nearest to them, frame by frame: each
// piece is anchored to the face's rest vertex nearest to each of its own
// vertices (and, where that gives fewer than kMinPieceAnchors, the ones
// nearest its centre), and takes in every frame the rigid motion (rotation
// and translation, Umeyama without scale) that best maps the better half of
// those anchors' rest positions onto the frame's (least trimmed squares:
// the half that moves together). So an eyeball moves with its socket's rim
// but not down with the lids that close over it, the lower teeth with the
// lower lip and chin, and no piece bends.
//
//   PieceAnchors a = anchor_pieces(face_rest, pieces_F, pieces_V);
//   Eigen::MatrixX3d moved = carry_pieces(a, face_rest, face_frame, pieces_V);
// Plain Eigen.
#include <Eigen/Dense>
#include <vector>

namespace furrow {

constexpr int kMinPieceAnchors = 12;
// Concentration steps of the trimmed fit at most (it settles in 2-4).
constexpr int kTrimSteps = 10;

struct PieceAnchors {
  std::vector<std::vector<int>> piece_vertices;  // per piece, its vertices (of the pieces' mesh)
  std::vector<std::vector<int>> anchors;         // per piece, the face vertices it moves with
};

// `face_rest`: the face's vertices at rest (V × 3); `pieces_F`, `pieces_V`:
// every other piece as one mesh, at rest, in the face's frame. Throws
// std::invalid_argument for a face of fewer than 3 vertices.
PieceAnchors anchor_pieces(const Eigen::MatrixX3d& face_rest, const Eigen::MatrixX3i& pieces_F, const Eigen::MatrixX3d& pieces_V);

// The pieces' vertices where `face_frame` (the face's vertices in a frame,
// in the order of face_rest) carries them.
Eigen::MatrixX3d carry_pieces(const PieceAnchors& anchors, const Eigen::MatrixX3d& face_rest, const Eigen::MatrixX3d& face_frame,
                              const Eigen::MatrixX3d& pieces_rest);

}  // namespace furrow
