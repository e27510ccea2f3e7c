#pragma once
// Meshes written as a user's tools write them, for the tests of what
// Furrow does with meshes from elsewhere.
#include <Eigen/Dense>
#include <filesystem>
#include <fstream>
#include <functional>
#include <set>

namespace furrow::test {

// An OBJ of `V` and `F` (no UVs), as a tool that got some winding wrong
// would write it: `reverse(t)` says which triangles to write reversed,
// `stray` vertices are written first, unused.
// Triangles in `skip` are left out (a hole).
inline std::filesystem::path write_obj(const std::filesystem::path& p, const Eigen::MatrixX3d& V, const Eigen::MatrixX3i& F,
                                       const std::function<bool(int)>& reverse, int stray = 0, const std::set<int>& skip = {}) {
  std::ofstream out(p);
  out.precision(17);  // positions back exactly
  for (int s = 0; s < stray; ++s) out << "v " << 100 + s << " 0 0\n";
  for (Eigen::Index v = 0; v < V.rows(); ++v) out << "v " << V(v, 0) << ' ' << V(v, 1) << ' ' << V(v, 2) << '\n';
  for (Eigen::Index t = 0; t < F.rows(); ++t) {
    if (skip.count(int(t))) continue;
    const int a = F(t, 0) + 1 + stray, b = F(t, 1) + 1 + stray, c = F(t, 2) + 1 + stray;
    if (reverse(int(t))) out << "f " << a << ' ' << c << ' ' << b << '\n';
    else out << "f " << a << ' ' << b << ' ' << c << '\n';
  }
  return p;
}

}  // namespace furrow::test
