#include "base/geometry/face_facing.h"

#include "base/geometry/box_rotations.h"

namespace furrow {

Eigen::Matrix3d face_facing(const Eigen::MatrixX3d& V, const std::vector<int>& landmarks) {
  auto at = [&](size_t k) { return k < landmarks.size() && landmarks[k] >= 0 && landmarks[k] < V.rows() ? landmarks[k] : -1; };
  if (at(36) < 0 || at(45) < 0) return Eigen::Matrix3d::Identity();
  Eigen::Vector3d mouth = Eigen::Vector3d::Zero();
  int n = 0;
  for (size_t k : {48, 54, 51, 57, 62, 66})
    if (at(k) >= 0) mouth += V.row(at(k)).transpose(), ++n;
  if (n == 0) return Eigen::Matrix3d::Identity();
  mouth /= n;
  const Eigen::Vector3d right_eye = V.row(at(36)).transpose(), left_eye = V.row(at(45)).transpose();
  const Eigen::Vector3d across = left_eye - right_eye;
  Eigen::Vector3d up = 0.5 * (right_eye + left_eye) - mouth;
  Eigen::Vector3d front = across.cross(up);
  if (front.norm() < 1e-12 * std::max(1.0, across.norm() * up.norm())) return Eigen::Matrix3d::Identity();
  front.normalize();
  up = (up - up.dot(front) * front).normalized();
  Eigen::Matrix3d frame;
  frame << up.cross(front), up, front;
  return nearest_box_rotation(frame);
}

}  // namespace furrow
