#include "base/geometry/orient_triangles.h"

#include <cstdint>
#include <queue>
#include <unordered_map>

namespace furrow {

namespace {

uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

// Whether triangle t walks the edge a -> b (rather than b -> a).
bool walks(const std::array<int, 3>& t, int a, int b) {
  for (int k = 0; k < 3; ++k)
    if (t[size_t(k)] == a && t[size_t((k + 1) % 3)] == b) return true;
  return false;
}

void reverse(std::array<int, 3>& t) { std::swap(t[1], t[2]); }

}  // namespace

OrientationReport orient_triangles(std::vector<std::array<int, 3>>& tris, const std::vector<TriMesh::Point>& positions) {
  OrientationReport rep;
  const size_t n = tris.size();
  // Triangles of each undirected edge; an edge with more than two (a fin)
  // does not carry orientation: which side would be "opposite" is undefined.
  std::unordered_map<uint64_t, std::vector<size_t>> by_edge;
  by_edge.reserve(n * 2);
  for (size_t t = 0; t < n; ++t)
    for (int k = 0; k < 3; ++k) by_edge[edge_key(tris[t][size_t(k)], tris[t][size_t((k + 1) % 3)])].push_back(t);
  const std::vector<std::array<int, 3>> original = tris;
  std::vector<int> component(n, -1);
  std::vector<size_t> members;
  for (size_t seed = 0; seed < n; ++seed) {
    if (component[seed] >= 0) continue;
    const int c = int(rep.components++);
    members.clear();
    bool consistent = true;
    std::queue<size_t> queue;
    component[seed] = c;
    queue.push(seed);
    while (!queue.empty()) {
      const size_t t = queue.front();
      queue.pop();
      members.push_back(t);
      for (int k = 0; k < 3; ++k) {
        const int a = tris[t][size_t(k)], b = tris[t][size_t((k + 1) % 3)];
        const auto& around = by_edge.at(edge_key(a, b));
        if (around.size() != 2) continue;
        const size_t u = around[0] == t ? around[1] : around[0];
        // A consistent neighbour walks b -> a.
        if (component[u] < 0) {
          if (walks(tris[u], a, b)) reverse(tris[u]);
          component[u] = c;
          queue.push(u);
        } else if (walks(tris[u], a, b)) {
          consistent = false;
        }
      }
    }
    if (!consistent) rep.non_orientable_components++;
    // Outward: Σ area-normal · (triangle centroid − component centroid) > 0.
    TriMesh::Point centroid(0, 0, 0);
    double area_sum = 0;
    std::vector<TriMesh::Point> normals(members.size()), centres(members.size());
    for (size_t i = 0; i < members.size(); ++i) {
      const auto& t = tris[members[i]];
      const TriMesh::Point &p0 = positions[size_t(t[0])], &p1 = positions[size_t(t[1])], &p2 = positions[size_t(t[2])];
      normals[i] = OpenMesh::cross(p1 - p0, p2 - p0) * 0.5;
      centres[i] = (p0 + p1 + p2) / 3.0;
      const double a = normals[i].norm();
      centroid += centres[i] * a;
      area_sum += a;
    }
    if (area_sum > 0) centroid /= area_sum;
    double outward = 0;
    for (size_t i = 0; i < members.size(); ++i) outward += OpenMesh::dot(normals[i], centres[i] - centroid);
    if (outward < 0) {
      rep.components_turned_outward++;
      for (size_t t : members) reverse(tris[t]);
    }
  }
  for (size_t t = 0; t < n; ++t)
    if (!walks(original[t], tris[t][0], tris[t][1])) rep.reversed++;
  return rep;
}

}  // namespace furrow
