#pragma once
// Which way a face looks, from its landmarks: the frame whose columns are
// the face's right (the subject's left: the viewer's right), its up (the
// mouth to the eyes) and its front (out of the face), in the mesh's
// coordinates, snapped to the mesh's axes (a scan written z-up and facing
// -y gets exactly that; a face tilted a few degrees, the upright frame), so
// pictures of a mesh in any axis convention show the face, and those of
// the bundled y-up faces stay as they were.
//
//   Eigen::Matrix3d f = face_facing(V, landmarks);  // identity for a y-up face looking along +z
//   Eigen::Vector3d eye_direction = f * Eigen::Vector3d(0, 0, 1);
//
// Plain Eigen.
#include <Eigen/Dense>
#include <vector>

namespace furrow {

// `landmarks`: the 68 iBUG vertex indices (-1 where missing). Identity
// without the outer eye corners (36, 45) and a mouth point (48, 54, 51,
// 57, 62 or 66), or where they span no plane.
Eigen::Matrix3d face_facing(const Eigen::MatrixX3d& V, const std::vector<int>& landmarks);

}  // namespace furrow
