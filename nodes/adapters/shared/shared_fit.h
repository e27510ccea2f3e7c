#pragma once
// The fitted tensorization (uv_fit.h) of a topology at a size, factored once
// per process and shared by every frame and node that asks for it (a
// sequence's frames share a topology: one factorization, then one
// back-substitution each). For the node adapters.
#include <memory>

#include "base/geometry/tri_mesh.h"
#include "nodes/stages/tensorize/uv_fit.h"

namespace furrow {

// Throws std::invalid_argument when the mesh has no UVs.
std::shared_ptr<const UvFit> shared_fit(const TriMesh& mesh, int size);

}  // namespace furrow
