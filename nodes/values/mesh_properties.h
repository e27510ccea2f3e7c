#pragma once
// A mesh value's named per-vertex data as plain Eigen, for the node
// adapters that hand it to an algorithm (render, tensorize, displace,
// subdivide, kept depth), and back.
#include <Eigen/Dense>
#include <Eigen/SparseCore>
#include <string>

#include "graph/api/types/sequence.h"
#include "nodes/values/mesh.h"

namespace furrow {

// Throws std::runtime_error "the mesh has no scalar property 'x' (it has:
// a, b)" when the mesh lacks it.
Eigen::VectorXd scalar_property(const Mesh& mesh, const std::string& name);

// The same for frame i of a seq<mesh> input, the error naming the port and
// the frame ("input 'meshes' frame 3: the mesh has no ...").
Eigen::VectorXd frame_scalar_property(const Sequence& frames, size_t i, const std::string& name, const std::string& port);

// `in` on another topology (triangles F, positions V, corner UVs F.rows() × 6
// or empty), each of its per-vertex scalar and vector properties carried
// over as `property_map` × the old values (new vertices × old vertices: an
// interpolation such as a subdivision's). Throws std::invalid_argument for
// a map of the wrong shape.
Mesh remeshed(const Mesh& in, const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& V, const Eigen::MatrixXd& corner_uv,
              const Eigen::SparseMatrix<double>& property_map);

}  // namespace furrow
