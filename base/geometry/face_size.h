#pragma once
// A face's size from its landmarks, in the mesh's own units: the RMS
// distance of those vertices from their centroid. Landmarks span a face the
// same way on any mesh (a face mask, a whole head, cm or mm), so the ratio
// of two meshes' values is their size and unit ratio, where bounding boxes
// would compare a head with a face.
//
//   double s = face_size(V, {36, 45, 30, 48, 54});   // vertex indices into V
#include <Eigen/Dense>
#include <vector>

namespace furrow {

// 0 for fewer than 3 vertices; throws std::invalid_argument for an index
// out of range.
double face_size(const Eigen::MatrixX3d& V, const std::vector<int>& vertices);

}  // namespace furrow
