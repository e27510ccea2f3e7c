#include "nodes/adapters/shared/shared_fit.h"

#include <list>
#include <mutex>
#include <stdexcept>
#include <string>
#include <utility>

#include "graph/api/hash.h"

namespace furrow {

namespace {
// What a fit depends on: the corners' vertices and UVs (not the positions,
// not the per-vertex properties).
std::string fit_key(const TriMesh& mesh, int size) {
  Hasher h;
  h.add(size).add(uint64_t(mesh.n_vertices()));
  for (auto f : mesh.faces())
    for (auto he : mesh.fh_range(f)) {
      const auto tc = mesh.texcoord2D(he);
      h.add(mesh.to_vertex_handle(he).idx()).add(double(tc[0])).add(double(tc[1]));
    }
  return h.digest().hex();
}

// A factored fit per topology and size, shared by the frames that come
// through one process (a sequence's frames share a topology: one
// factorization, then a back-substitution each). A few are kept, the most
// recently used first.
}  // namespace

std::shared_ptr<const UvFit> shared_fit(const TriMesh& mesh, int size) {
  static std::mutex mutex;
  static std::list<std::pair<std::string, std::shared_ptr<const UvFit>>> recent;
  constexpr size_t kKept = 4;
  if (!mesh.has_halfedge_texcoords2D()) throw std::invalid_argument("tensorize: the mesh has no UVs");
  const std::string key = fit_key(mesh, size);
  {
    std::lock_guard<std::mutex> lock(mutex);
    for (auto it = recent.begin(); it != recent.end(); ++it)
      if (it->first == key) {
        recent.splice(recent.begin(), recent, it);
        return it->second;
      }
  }
  auto fit = std::make_shared<const UvFit>(mesh, size);  // outside the lock: frames of other topologies go on
  std::lock_guard<std::mutex> lock(mutex);
  recent.emplace_front(key, fit);
  if (recent.size() > kKept) recent.pop_back();
  return fit;
}

}  // namespace furrow
