#pragma once
// A mesh value's named per-vertex scalar as a plain vector, for the node
// adapters that hand one to an algorithm (render, tensorize, displace,
// subdivide, kept depth).
#include <Eigen/Dense>
#include <string>

#include "nodes/values/mesh.h"

namespace furrow {

// Throws std::runtime_error "the mesh has no scalar property 'x' (it has:
// a, b)" when the mesh lacks it.
Eigen::VectorXd scalar_property(const Mesh& mesh, const std::string& name);

}  // namespace furrow
