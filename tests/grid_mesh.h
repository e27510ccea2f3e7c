#pragma once
// A small triangulated square for geometry tests: n × n vertices over
// [0, 1]² (row-major, vertex i·n + j at x = j/(n−1), y = i/(n−1)), z from
// `height(x, y)`, diagonals alternating so vertex valences vary (4 and 8).
#include <Eigen/Dense>
#include <functional>

namespace furrow::testing {

struct GridMesh {
  Eigen::MatrixX3i F;
  Eigen::MatrixX3d V;
};

inline GridMesh grid_mesh(int n, const std::function<double(double, double)>& height = {}) {
  GridMesh g;
  g.V.resize(n * n, 3);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const double x = double(j) / (n - 1), y = double(i) / (n - 1);
      g.V.row(i * n + j) << x, y, height ? height(x, y) : 0.0;
    }
  g.F.resize(2 * (n - 1) * (n - 1), 3);
  int f = 0;
  for (int i = 0; i + 1 < n; ++i)
    for (int j = 0; j + 1 < n; ++j) {
      const int a = i * n + j, b = a + 1, c = a + n, d = c + 1;
      if ((i + j) % 2) {
        g.F.row(f++) << a, b, d;
        g.F.row(f++) << a, d, c;
      } else {
        g.F.row(f++) << a, b, c;
        g.F.row(f++) << b, d, c;
      }
    }
  return g;
}

}  // namespace furrow::testing
