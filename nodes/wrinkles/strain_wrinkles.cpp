#include "nodes/wrinkles/strain_wrinkles.h"

#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <stdexcept>

#include "base/mesh_arrays.h"
#include "base/vertex_normals.h"
#include "nodes/noise/fractal_noise.h"

namespace furrow {
namespace {

std::vector<std::vector<int>> neighbours_of(const TriMesh& m) {
  std::vector<std::vector<int>> nb(m.n_vertices());
  for (auto v : m.vertices())
    for (auto w : m.vv_range(v)) nb[size_t(v.idx())].push_back(w.idx());
  return nb;
}

Eigen::Vector3d at(const Eigen::MatrixX3d& p, int v) { return p.row(v).transpose(); }

void check_sizes(const TriMesh& topology, const Eigen::MatrixX3d& a, const Eigen::MatrixX3d& b) {
  const auto n = Eigen::Index(topology.n_vertices());
  if (a.rows() != n || b.rows() != n)
    throw std::invalid_argument("wrinkles: positions do not match the mesh's " +
                                std::to_string(topology.n_vertices()) + " vertices");
}

// Smooth 0→1 for t in [0, 1].
double smooth01(double t) {
  t = std::clamp(t, 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

// A hash of 64 bits to a double in [-1, 1].
double unit_hash(uint64_t x) {
  x += 0x9e3779b97f4a7c15ull;
  x = (x ^ (x >> 30)) * 0xbf58476d1ce4e5b9ull;
  x = (x ^ (x >> 27)) * 0x94d049bb133111ebull;
  x ^= x >> 31;
  return double(x >> 11) / double(1ull << 52) - 1.0;
}

}  // namespace

SubjectTraits subject_traits(const Eigen::VectorXd& w, double variation) {
  // Fixed pseudo-random projections of the identity weights; tanh keeps the
  // traits within 1 ± variation however extreme the subject.
  auto projection = [&](uint64_t salt) {
    double s = 0;
    for (Eigen::Index k = 0; k < w.size(); ++k) s += w[k] * unit_hash(salt * 1000003ull + uint64_t(k));
    return std::tanh(s / std::sqrt(double(std::max<Eigen::Index>(1, w.size())) / 3.0));
  };
  SubjectTraits t;
  t.wavelength = 1 + variation * projection(1);
  t.depth = 1 + variation * projection(2);
  t.sharpness = 1 + variation * projection(3);
  uint64_t seed = 0x51ed27u;
  for (Eigen::Index k = 0; k < w.size(); ++k) seed = seed * 1099511628211ull ^ uint64_t(std::llround(w[k] * 1e6));
  t.seed = seed;
  return t;
}

Eigen::MatrixX3d displace_along_normals(const TriMesh& topology, const Eigen::MatrixX3d& p, const Eigen::VectorXd& d) {
  if (d.size() != Eigen::Index(topology.n_vertices()))
    throw std::invalid_argument("displacement has " + std::to_string(d.size()) + " values for " +
                                std::to_string(topology.n_vertices()) + " vertices");
  const Eigen::MatrixX3d n = vertex_normals(triangles_of(topology), p);
  Eigen::MatrixX3d out = p;
  for (Eigen::Index v = 0; v < d.size(); ++v) out.row(v) += d[v] * n.row(v);
  return out;
}

WrinkleFields compression_field(const TriMesh& topology, const Eigen::MatrixX3d& p0, const Eigen::MatrixX3d& p1,
                                int smoothing_iterations) {
  check_sizes(topology, p0, p1);
  const Eigen::MatrixX3i tris = triangles_of(topology);
  const Eigen::Index nv = Eigen::Index(topology.n_vertices());
  // Per-vertex area-weighted sums of compression and of the compression
  // structure tensor c·d·dᵀ (a line field: d and −d are the same).
  Eigen::VectorXd area = Eigen::VectorXd::Zero(nv), csum = Eigen::VectorXd::Zero(nv);
  std::vector<Eigen::Matrix3d> tensor(size_t(nv), Eigen::Matrix3d::Zero());
  for (Eigen::Index f = 0; f < tris.rows(); ++f) {
    const int t[3] = {tris(f, 0), tris(f, 1), tris(f, 2)};
    const Eigen::Vector3d e1 = at(p0, t[1]) - at(p0, t[0]), e2 = at(p0, t[2]) - at(p0, t[0]);
    const Eigen::Vector3d n = e1.cross(e2);
    const double a = 0.5 * n.norm();
    if (a <= 1e-300) continue;
    const Eigen::Vector3d t1 = e1.normalized(), t2 = n.normalized().cross(t1);
    Eigen::Matrix2d rest;
    rest << e1.norm(), e2.dot(t1), 0, e2.dot(t2);
    Eigen::Matrix<double, 3, 2> deformed;
    deformed.col(0) = at(p1, t[1]) - at(p1, t[0]);
    deformed.col(1) = at(p1, t[2]) - at(p1, t[0]);
    const Eigen::Matrix<double, 3, 2> F = deformed * rest.inverse();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> es(F.transpose() * F);  // right Cauchy-Green tensor
    const double stretch = std::sqrt(std::max(es.eigenvalues()[0], 0.0));    // smallest principal stretch
    const double c = std::max(0.0, 1.0 - stretch);
    const Eigen::Vector2d u = es.eigenvectors().col(0);
    const Eigen::Vector3d d = (u.x() * t1 + u.y() * t2).normalized();
    for (int v : t) {
      area[v] += a;
      csum[v] += a * c;
      tensor[size_t(v)] += a * c * d * d.transpose();
    }
  }
  // Smoothing over neighbours (uniform weights) removes triangle-scale noise.
  const auto nb = neighbours_of(topology);
  for (int it = 0; it < smoothing_iterations; ++it) {
    Eigen::VectorXd a2 = area, c2 = csum;
    std::vector<Eigen::Matrix3d> t2 = tensor;
    for (Eigen::Index v = 0; v < nv; ++v) {
      for (int w : nb[size_t(v)]) {
        a2[v] += area[w], c2[v] += csum[w];
        t2[size_t(v)] += tensor[size_t(w)];
      }
    }
    area.swap(a2), csum.swap(c2), tensor.swap(t2);
  }
  WrinkleFields f;
  f.compression.resize(nv);
  f.direction.resize(nv, 3);
  for (Eigen::Index v = 0; v < nv; ++v) {
    f.compression[v] = area[v] > 0 ? csum[v] / area[v] : 0;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(tensor[size_t(v)]);
    Eigen::Vector3d d = es.eigenvectors().col(2);
    if (es.eigenvalues()[2] <= 0) d = Eigen::Vector3d::UnitY();
    f.direction.row(v) = d.transpose();
  }
  return f;
}

namespace {

// Aligns the signs of the line field: walk outward from the most compressed
// vertices, flipping each newly reached direction to agree with the vertex it
// was reached from. First within each wrinkling region alone, so that a
// region's signs do not depend on a path through smooth skin from another
// region (a smile used to flip parts of the forehead's field and move its crests).
void align_directions(WrinkleFields& f, const std::vector<std::vector<int>>& nb, double strain_threshold) {
  const Eigen::Index nv = f.compression.size();
  std::vector<int> order(static_cast<size_t>(nv));
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return f.compression[a] > f.compression[b]; });
  std::vector<uint8_t> seen(size_t(nv), 0);
  auto align_from = [&](int start, double min_compression) {
    seen[size_t(start)] = 1;
    std::queue<int> q;
    q.push(start);
    while (!q.empty()) {
      const int v = q.front();
      q.pop();
      for (int w : nb[size_t(v)]) {
        if (seen[size_t(w)] || f.compression[w] < min_compression) continue;
        seen[size_t(w)] = 1;
        if (f.direction.row(w).dot(f.direction.row(v)) < 0) f.direction.row(w) *= -1;
        q.push(w);
      }
    }
  };
  const double wrinkling = 0.5 * strain_threshold;
  for (int start : order)
    if (!seen[size_t(start)] && f.compression[start] >= wrinkling) align_from(start, wrinkling);
  for (int start : order)
    if (!seen[size_t(start)]) align_from(start, -1);
}

// The crests' phase: least squares for φ_j − φ_i ≈ k·d̄·(p_j − p_i) on every
// edge, weighted toward compressed edges, anchored below.
Eigen::VectorXd crest_phase(const WrinkleFields& f, const std::vector<std::vector<int>>& nb, const Eigen::MatrixX3d& p0,
                            double wavelength, double strain_threshold, uint64_t seed) {
  const Eigen::Index nv = f.compression.size();
  GradientNoise3 noise(seed);
  auto k_at = [&](const Eigen::Vector3d& p) {
    // Slow variation of the local wavelength bends and breaks the crests.
    const double s = 1.0 / (3.0 * wavelength);
    return 2 * M_PI / wavelength * (1 + 0.12 * noise(p.x() * s, p.y() * s, p.z() * s));
  };
  std::vector<Eigen::Triplet<double>> trip;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(nv);
  Eigen::VectorXd diag = Eigen::VectorXd::Zero(nv);
  for (Eigen::Index v = 0; v < nv; ++v)
    for (int w : nb[size_t(v)]) {
      if (w <= v) continue;
      const Eigen::Vector3d dv = f.direction.row(v).transpose(), dw = f.direction.row(w).transpose();
      const double agree = dv.dot(dw);
      const double strength = std::max(f.compression[v], f.compression[w]);
      const double weight = 1e-6 + (agree > 0.5 ? smooth01(strength / strain_threshold) : 0.0);
      const Eigen::Vector3d pv = at(p0, int(v)), pw = at(p0, w);
      const double target = k_at(0.5 * (pv + pw)) * (0.5 * (dv + dw)).dot(pw - pv);
      trip.emplace_back(int(v), w, -weight);
      trip.emplace_back(w, int(v), -weight);
      diag[v] += weight, diag[w] += weight;
      rhs[v] -= weight * target, rhs[w] += weight * target;
    }
  // Anchor: a pull of every vertex toward φ0 = k·d·(p − c), c the subject's
  // face centre: the phase if k and d were constant. The edge terms alone fix
  // φ only up to a constant per region, and that constant depended on the
  // rest of the face, so crests slid as an expression grew or another joined
  // in. Real skin folds in the same places each time (and a learned model
  // needs it to): with this anchor a brow raise at 0.6 and at 1, or with a
  // smile, has crests in the same places (correlation > 0.95, see
  // test_face_data). As strong as one edge, so the edges still bend the crests
  // and the slow wavelength noise still breaks them up locally. A flipped d
  // flips φ0 and cos φ is even: the line field's sign does not matter.
  constexpr double kAnchor = 1.0;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (Eigen::Index v = 0; v < nv; ++v) centre += at(p0, int(v));
  centre /= double(std::max<Eigen::Index>(nv, 1));
  for (Eigen::Index v = 0; v < nv; ++v) {
    trip.emplace_back(int(v), int(v), diag[v] + kAnchor);
    rhs[v] += kAnchor * (2 * M_PI / wavelength) * f.direction.row(v).dot(at(p0, int(v)) - centre);
  }
  Eigen::SparseMatrix<double> L(nv, nv);
  L.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(L);
  if (solver.info() != Eigen::Success) throw std::runtime_error("wrinkles: phase system could not be factorised");
  return solver.solve(rhs);
}

// The furrow profile, its amplitude from compression, irregular along the
// crests, plus the static fine detail.
Eigen::VectorXd furrow_displacement(const WrinkleFields& f, const Eigen::MatrixX3d& p0, const WrinkleParams& prm,
                                    const SubjectTraits& traits, double wavelength, uint64_t seed) {
  const Eigen::Index nv = f.compression.size();
  const double sharp = std::max(0.5, prm.sharpness * traits.sharpness);
  const double depth = prm.depth * traits.depth;
  GradientNoise3 detail(seed ^ 0xfeedULL), breakup(seed ^ 0xb1ea7ULL);
  Eigen::VectorXd disp(nv);
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Eigen::Vector3d p = at(p0, int(v));
    const double c = f.compression[v];
    const double excess = std::max(0.0, c - prm.strain_threshold);
    double amp = depth * (1 - std::exp(-excess / std::max(prm.strain_saturation, 1e-9)));
    const double bs = 1.0 / (2.5 * wavelength);
    amp *= std::clamp(0.75 + 0.6 * breakup(p.x() * bs, p.y() * bs, p.z() * bs), 0.15, 1.2);
    const double u = 0.5 * (1 + std::cos(f.phase[v]));
    double d = amp * (0.3 - std::pow(u, sharp));
    // Static fine detail: two octaves of noise on the neutral skin.
    const double fs = 1.0 / std::max(prm.fine_detail_size, 1e-9);
    d += prm.fine_detail * (detail(p.x() * fs, p.y() * fs, p.z() * fs) +
                            0.5 * detail(2 * p.x() * fs + 17.1, 2 * p.y() * fs, 2 * p.z() * fs));
    disp[v] = d;
  }
  return disp;
}

}  // namespace

Eigen::VectorXd strain_wrinkles(const TriMesh& topology, const Eigen::MatrixX3d& p0, const Eigen::MatrixX3d& p1,
                                const WrinkleParams& prm, const SubjectTraits& traits, WrinkleFields* out_fields) {
  WrinkleFields f = compression_field(topology, p0, p1, prm.smoothing_iterations);
  const auto nb = neighbours_of(topology);
  const uint64_t seed = prm.seed * 0x9e3779b97f4a7c15ull ^ traits.seed;
  align_directions(f, nb, prm.strain_threshold);
  const double wavelength = std::max(prm.wavelength * traits.wavelength, 1e-6);
  f.phase = crest_phase(f, nb, p0, wavelength, prm.strain_threshold, seed);
  Eigen::VectorXd disp = furrow_displacement(f, p0, prm, traits, wavelength, seed);
  if (out_fields) *out_fields = std::move(f);
  return disp;
}

}  // namespace furrow
