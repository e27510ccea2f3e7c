// plan_adaptive_loop: red-green refinement in passes. A level's first pass
// splits the flagged triangles plus the closure (two split edges, or an
// edge whose half is split: neighbours differ by one level at most); later
// passes split whatever still has two split edges, until none does. At the
// end, a triangle with one split edge is halved (green). Every pass is a
// stencil (new vertices × old), composed into the plan.
#include "nodes/stages/subdivision/adaptive_loop.h"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <unordered_map>

namespace furrow {

namespace {

struct Tri {
  std::array<int, 3> v;
  std::array<double, 6> uv;  // per corner (u, v)
};

uint64_t edge_key(int a, int b) {
  if (a > b) std::swap(a, b);
  return (uint64_t(uint32_t(a)) << 32) | uint32_t(b);
}

std::array<double, 2> corner(const Tri& t, int k) { return {t.uv[size_t(2 * k)], t.uv[size_t(2 * k + 1)]}; }
std::array<double, 2> mid_uv(const Tri& t, int i, int j) {
  return {0.5 * (t.uv[size_t(2 * i)] + t.uv[size_t(2 * j)]), 0.5 * (t.uv[size_t(2 * i + 1)] + t.uv[size_t(2 * j + 1)])};
}
Tri make_tri(int a, int b, int c, std::array<double, 2> ua, std::array<double, 2> ub, std::array<double, 2> uc) {
  return {{a, b, c}, {ua[0], ua[1], ub[0], ub[1], uc[0], uc[1]}};
}

class Refiner {
 public:
  Refiner(std::vector<Tri> faces, int vertices, Eigen::MatrixXd data)
      : faces_(std::move(faces)), nv_(vertices), data_(std::move(data)) {
    loop_.resize(nv_, nv_), loop_.setIdentity();
    linear_ = loop_;
  }

  // One pass: split `marked` plus its closure; returns how many were split.
  // `smooth`: old vertices whose every triangle is split get Loop's vertex mask.
  int pass(std::vector<uint8_t> marked, bool smooth) {
    index_edges();
    close(marked);
    int split = 0;
    for (uint8_t m : marked) split += m;
    if (!split) return 0;

    std::vector<Eigen::Triplet<double>> lt, pt;
    const int old = nv_;
    vertex_rows(marked, smooth, lt, pt);
    std::vector<Tri> next;
    next.reserve(faces_.size() + 3 * size_t(split));
    for (size_t f = 0; f < faces_.size(); ++f) {
      const Tri& t = faces_[f];
      if (!marked[f]) {
        next.push_back(t);
        continue;
      }
      const int a = t.v[0], b = t.v[1], c = t.v[2];
      const int ab = midpoint(a, b, lt, pt), bc = midpoint(b, c, lt, pt), ca = midpoint(c, a, lt, pt);
      const auto ua = corner(t, 0), ub = corner(t, 1), uc = corner(t, 2);
      const auto uab = mid_uv(t, 0, 1), ubc = mid_uv(t, 1, 2), uca = mid_uv(t, 2, 0);
      next.push_back(make_tri(a, ab, ca, ua, uab, uca));
      next.push_back(make_tri(ab, b, bc, uab, ub, ubc));
      next.push_back(make_tri(ca, bc, c, uca, ubc, uc));
      next.push_back(make_tri(ab, bc, ca, uab, ubc, uca));
    }
    faces_ = std::move(next);
    Eigen::SparseMatrix<double> L(nv_, old), P(nv_, old);
    L.setFromTriplets(lt.begin(), lt.end());
    P.setFromTriplets(pt.begin(), pt.end());
    loop_ = Eigen::SparseMatrix<double>(L * loop_);
    linear_ = Eigen::SparseMatrix<double>(P * linear_);
    data_ = P * data_;
    return split;
  }

  // Triangles that still have two or more split edges, or a split edge whose half is split.
  std::vector<uint8_t> unbalanced() {
    index_edges();
    std::vector<uint8_t> m(faces_.size(), 0);
    close(m);
    return m;
  }

  const std::vector<Tri>& faces() const { return faces_; }
  const Eigen::MatrixXd& data() const { return data_; }
  const Eigen::SparseMatrix<double>& loop() const { return loop_; }
  const Eigen::SparseMatrix<double>& linear() const { return linear_; }
  bool has_midpoint(int a, int b) const { return mid_.count(edge_key(a, b)) > 0; }
  int midpoint_of(int a, int b) const { return mid_.at(edge_key(a, b)); }

 private:
  void index_edges() {
    edge_faces_.clear();
    for (size_t f = 0; f < faces_.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        auto& list = edge_faces_[edge_key(faces_[f].v[size_t(k)], faces_[f].v[size_t((k + 1) % 3)])];
        list.push_back(int(f));
        if (list.size() > 2)
          throw std::invalid_argument(fmt::format("adaptive Loop: edge {}-{} is shared by three or more triangles (non-manifold)",
                                                  faces_[f].v[size_t(k)], faces_[f].v[size_t((k + 1) % 3)]));
      }
  }

  // Is edge (a, b) split once this pass is done: its midpoint exists, or a
  // marked triangle holds it.
  bool will_split(int a, int b, const std::vector<uint8_t>& marked) const {
    if (has_midpoint(a, b)) return true;
    auto it = edge_faces_.find(edge_key(a, b));
    if (it == edge_faces_.end()) return false;
    for (int f : it->second)
      if (marked[size_t(f)]) return true;
    return false;
  }

  void close(std::vector<uint8_t>& marked) const {
    for (bool changed = true; changed;) {
      changed = false;
      for (size_t f = 0; f < faces_.size(); ++f) {
        if (marked[f]) continue;
        int split = 0;
        bool deep = false;
        for (int k = 0; k < 3; ++k) {
          const int a = faces_[f].v[size_t(k)], b = faces_[f].v[size_t((k + 1) % 3)];
          if (!will_split(a, b, marked)) continue;
          ++split;
          if (has_midpoint(a, b)) {
            const int m = midpoint_of(a, b);
            deep = deep || will_split(a, m, marked) || will_split(m, b, marked);
          }
        }
        if (split >= 2 || deep) marked[f] = 1, changed = true;
      }
    }
  }

  // Rows of the old vertices: identity, or Loop's vertex mask where every
  // triangle around the vertex is split and no edge of it was split before.
  void vertex_rows(const std::vector<uint8_t>& marked, bool smooth, std::vector<Eigen::Triplet<double>>& lt,
                   std::vector<Eigen::Triplet<double>>& pt) const {
    std::vector<uint8_t> all_marked(size_t(nv_), 1), touched(size_t(nv_), 0);
    std::vector<std::vector<int>> ring(static_cast<size_t>(nv_));
    std::vector<std::vector<int>> boundary(static_cast<size_t>(nv_));
    for (size_t f = 0; f < faces_.size(); ++f)
      for (int k = 0; k < 3; ++k) {
        const int a = faces_[f].v[size_t(k)], b = faces_[f].v[size_t((k + 1) % 3)];
        touched[size_t(a)] = 1;
        if (!marked[f] || has_midpoint(a, b)) all_marked[size_t(a)] = all_marked[size_t(b)] = 0;
        ring[size_t(a)].push_back(b), ring[size_t(b)].push_back(a);
        if (edge_faces_.at(edge_key(a, b)).size() == 1) boundary[size_t(a)].push_back(b), boundary[size_t(b)].push_back(a);
      }
    for (int v = 0; v < nv_; ++v) {
      pt.emplace_back(v, v, 1.0);
      if (!smooth || !touched[size_t(v)] || !all_marked[size_t(v)]) {
        lt.emplace_back(v, v, 1.0);
        continue;
      }
      auto& r = ring[size_t(v)];
      std::sort(r.begin(), r.end());
      r.erase(std::unique(r.begin(), r.end()), r.end());
      auto& bd = boundary[size_t(v)];
      std::sort(bd.begin(), bd.end());
      bd.erase(std::unique(bd.begin(), bd.end()), bd.end());
      if (!bd.empty()) {
        if (bd.size() != 2) {  // a corner where boundaries meet: keep it
          lt.emplace_back(v, v, 1.0);
          continue;
        }
        lt.emplace_back(v, v, 0.75), lt.emplace_back(v, bd[0], 0.125), lt.emplace_back(v, bd[1], 0.125);
        continue;
      }
      const double n = double(r.size());
      const double c = 3.0 / 8 + 0.25 * std::cos(2 * M_PI / n);
      const double beta = (5.0 / 8 - c * c) / n;
      lt.emplace_back(v, v, 1 - n * beta);
      for (int w : r) lt.emplace_back(v, w, beta);
    }
  }

  // The midpoint of (a, b): reused when it exists (a hanging vertex from an
  // earlier pass, already in place), else a new vertex by Loop's edge mask.
  int midpoint(int a, int b, std::vector<Eigen::Triplet<double>>& lt, std::vector<Eigen::Triplet<double>>& pt) {
    const uint64_t key = edge_key(a, b);
    auto it = mid_.find(key);
    if (it != mid_.end()) return it->second;
    const int m = nv_++;
    mid_[key] = m;
    pt.emplace_back(m, a, 0.5), pt.emplace_back(m, b, 0.5);
    const auto& around = edge_faces_.at(key);
    if (around.size() == 2) {
      lt.emplace_back(m, a, 0.375), lt.emplace_back(m, b, 0.375);
      for (int f : around)
        for (int w : faces_[size_t(f)].v)
          if (w != a && w != b) lt.emplace_back(m, w, 0.125);
    } else {
      lt.emplace_back(m, a, 0.5), lt.emplace_back(m, b, 0.5);
    }
    return m;
  }

  std::vector<Tri> faces_;
  int nv_;
  Eigen::MatrixXd data_;
  Eigen::SparseMatrix<double> loop_, linear_;
  std::unordered_map<uint64_t, int> mid_;
  std::unordered_map<uint64_t, std::vector<int>> edge_faces_;
};

}  // namespace

SubdivisionPlan plan_adaptive_loop(const Eigen::MatrixX3i& F, const Eigen::MatrixXd& corner_uv, const Eigen::MatrixXd& displacement,
                                   const AdaptiveLoopOptions& o) {
  const int nv = int(displacement.rows());
  if (o.rule != "all" && o.rule != "max")
    throw std::invalid_argument("adaptive Loop: rule '" + o.rule + "' is neither 'all' nor 'max'");
  if (!(o.epsilon >= 0)) throw std::invalid_argument(fmt::format("adaptive Loop: epsilon {} is negative", o.epsilon));
  if (o.levels < 0) throw std::invalid_argument(fmt::format("adaptive Loop: levels {} is negative", o.levels));
  if (displacement.cols() < 1) throw std::invalid_argument("adaptive Loop: the displacement has no frames (columns)");
  const bool has_uv = corner_uv.size() > 0;
  if (has_uv && (corner_uv.rows() != F.rows() || corner_uv.cols() != 6))
    throw std::invalid_argument(fmt::format("adaptive Loop: corner UVs are {}×{}, expected {}×6", corner_uv.rows(), corner_uv.cols(), F.rows()));
  std::vector<Tri> faces(size_t(F.rows()));
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      if (F(f, k) < 0 || F(f, k) >= nv)
        throw std::invalid_argument(fmt::format("adaptive Loop: triangle {} names vertex {}; the displacement has {} rows", f, F(f, k), nv));
      faces[size_t(f)].v[size_t(k)] = F(f, k);
    }
    if (F(f, 0) == F(f, 1) || F(f, 1) == F(f, 2) || F(f, 0) == F(f, 2))
      throw std::invalid_argument(fmt::format("adaptive Loop: triangle {} repeats a vertex", f));
    for (int k = 0; k < 6; ++k) faces[size_t(f)].uv[size_t(k)] = has_uv ? corner_uv(f, k) : 0.0;
  }

  Refiner r(std::move(faces), nv, displacement.cwiseAbs());
  SubdivisionPlan plan;
  plan.input_faces = int(F.rows());
  for (int level = 0; level < o.levels; ++level) {
    // The rule, per frame, then the union over frames.
    const auto& tris = r.faces();
    const Eigen::MatrixXd& d = r.data();
    std::vector<uint8_t> flagged(tris.size(), 0);
    int n_flagged = 0;
    for (size_t f = 0; f < tris.size(); ++f) {
      for (Eigen::Index t = 0; t < d.cols() && !flagged[f]; ++t) {
        const double a = d(tris[f].v[0], t), b = d(tris[f].v[1], t), c = d(tris[f].v[2], t);
        flagged[f] = o.rule == "all" ? std::min({a, b, c}) > o.epsilon : std::max({a, b, c}) > o.epsilon;
      }
      n_flagged += flagged[f];
    }
    int split = r.pass(flagged, true);
    if (!split) break;
    for (auto m = r.unbalanced(); std::count(m.begin(), m.end(), 1); m = r.unbalanced()) split += r.pass(m, false);
    plan.refined_per_level.push_back(split);
    plan.flagged_per_level.push_back(n_flagged);
  }

  // Green closure: a triangle with one split edge becomes two.
  std::vector<std::array<int, 3>> out;
  std::vector<std::array<double, 6>> out_uv;
  for (const Tri& t : r.faces()) {
    int k_split = -1;
    for (int k = 0; k < 3; ++k)
      if (r.has_midpoint(t.v[size_t(k)], t.v[size_t((k + 1) % 3)])) k_split = k;
    if (k_split < 0) {
      out.push_back(t.v), out_uv.push_back(t.uv);
      continue;
    }
    const int i = k_split, j = (k_split + 1) % 3, l = (k_split + 2) % 3;
    const int a = t.v[size_t(i)], b = t.v[size_t(j)], c = t.v[size_t(l)], m = r.midpoint_of(a, b);
    const auto um = mid_uv(t, i, j), ua = corner(t, i), ub = corner(t, j), uc = corner(t, l);
    out.push_back({a, m, c}), out_uv.push_back({ua[0], ua[1], um[0], um[1], uc[0], uc[1]});
    out.push_back({m, b, c}), out_uv.push_back({um[0], um[1], ub[0], ub[1], uc[0], uc[1]});
  }
  plan.F.resize(Eigen::Index(out.size()), 3);
  if (has_uv) plan.corner_uv.resize(Eigen::Index(out.size()), 6);
  for (size_t f = 0; f < out.size(); ++f) {
    for (int k = 0; k < 3; ++k) plan.F(Eigen::Index(f), k) = out[f][size_t(k)];
    if (has_uv)
      for (int k = 0; k < 6; ++k) plan.corner_uv(Eigen::Index(f), k) = out_uv[f][size_t(k)];
  }
  plan.loop = r.loop();
  plan.linear = r.linear();
  return plan;
}

}  // namespace furrow
