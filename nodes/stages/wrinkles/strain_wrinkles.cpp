#include "nodes/stages/wrinkles/strain_wrinkles.h"

#include <Eigen/Geometry>
#include <Eigen/Sparse>
#include <algorithm>
#include <cmath>
#include <numeric>
#include <queue>
#include <stdexcept>

#include "base/geometry/mesh_arrays.h"
#include "base/geometry/surface_strain.h"
#include "base/geometry/vertex_normals.h"
#include "nodes/stages/noise/fractal_noise.h"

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

SubjectTraits subject_traits(const Eigen::VectorXd& w, double variation, double age) {
  // Fixed pseudo-random projections of the identity weights; tanh keeps the
  // traits within 1 ± variation however extreme the subject. Smooth in w, so
  // a subject between two others wrinkles between them (a seed hashed from
  // w, as before, made every face's pattern unrelated to every other's).
  auto projection = [&](uint64_t salt) {
    double s = 0;
    for (Eigen::Index k = 0; k < w.size(); ++k) s += w[k] * unit_hash(salt * 1000003ull + uint64_t(k));
    return std::tanh(s / std::sqrt(double(std::max<Eigen::Index>(1, w.size())) / 3.0));
  };
  SubjectTraits t;
  // The wavelength varies least: a subject's crests move by its change times
  // their distance from the layout's origin, and beyond a quarter of a
  // wavelength the pattern is another.
  t.wavelength = 1 + 0.07 * variation * projection(1);
  t.depth = 1 + variation * projection(2);
  t.sharpness = 1 + variation * projection(3);
  t.asymmetry = 0.5 * variation * projection(4);
  // Up to about half a wavelength: lines in one person break and wobble in
  // other places than in another.
  t.pattern_offset = 0.15 * Eigen::Vector3d(projection(5), projection(6), projection(7));
  t.age = age;
  return t;
}

AgeEffect age_effect(double age) {
  const double t = (std::clamp(age, 10.0, 95.0) - kReferenceAge) / 30.0;
  AgeEffect e;
  e.dynamic_depth = 1 + 0.4 * t;
  e.strain_threshold = 1 - 0.3 * t;
  e.static_detail = 1 + 0.5 * t;
  return e;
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
    const auto def = in_plane_deformation(at(p0, t[0]), at(p0, t[1]), at(p0, t[2]), at(p1, t[0]), at(p1, t[1]), at(p1, t[2]));
    if (!def) continue;
    const double a = def->area;
    const Eigen::Vector3d &t1 = def->t1, &t2 = def->t2;
    const Eigen::Matrix<double, 3, 2>& F = def->F;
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
                            const Eigen::MatrixX3d& pattern, const Eigen::Vector3d& origin,
                            const Eigen::Vector3d& offset, double wavelength,
                            double strain_threshold, double irregularity, uint64_t seed) {
  const Eigen::Index nv = f.compression.size();
  GradientNoise3 noise(seed);
  auto k_at = [&](int a, int b) {
    // Variation of the local wavelength over a few crests: the spacing of
    // real lines changes along the forehead by about a quarter.
    const Eigen::Vector3d p = 0.5 * (at(pattern, a) + at(pattern, b)) / (2.5 * wavelength) + offset;
    return 2 * M_PI / wavelength * (1 + (0.12 + 0.1 * irregularity) * noise(p.x(), p.y(), p.z()));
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
      const double target = k_at(int(v), w) * (0.5 * (dv + dw)).dot(pw - pv);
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
  // The anchor dominates the solution beyond a few edges (its weight is an
  // edge's, the Laplacian's is small at long wavelengths), so crests lie
  // where φ0 puts them: on the pattern's coordinates, the same skin for
  // every subject, measured from the layout's origin.
  for (Eigen::Index v = 0; v < nv; ++v) {
    trip.emplace_back(int(v), int(v), diag[v] + kAnchor);
    rhs[v] += kAnchor * (2 * M_PI / wavelength) * f.direction.row(v).dot(at(pattern, int(v)) - origin);
  }
  Eigen::SparseMatrix<double> L(nv, nv);
  L.setFromTriplets(trip.begin(), trip.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(L);
  if (solver.info() != Eigen::Success) throw std::runtime_error("wrinkles: phase system could not be factorised");
  return solver.solve(rhs);
}

// Noise lattices are axis-aligned: sampled with the face's axes they print a
// grid of crosses into the skin. A fixed oblique turn of the domain hides it.
Eigen::Vector3d oblique(const Eigen::Vector3d& p) {
  static const Eigen::Matrix3d turn = Eigen::AngleAxisd(0.61, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  return turn * p;
}

// A layout field's value at v, or `fallback` where the layout leaves it empty.
double field_at(const Eigen::VectorXd& f, Eigen::Index v, double fallback) { return f.size() ? f[v] : fallback; }

// The furrow profile, its amplitude from compression, irregular along the
// crests; in fold zones one crease instead of ripples.
Eigen::VectorXd furrow_displacement(const WrinkleFields& f, const Eigen::MatrixX3d& pattern, const SkinLayout& layout,
                                    const WrinkleParams& prm, const SubjectTraits& traits, double wavelength,
                                    uint64_t seed) {
  const Eigen::Index nv = f.compression.size();
  const AgeEffect age = age_effect(traits.age);
  const double sharp = std::max(0.5, prm.sharpness * traits.sharpness);
  const double depth = prm.depth * traits.depth * age.dynamic_depth;
  const double threshold = prm.strain_threshold * age.strain_threshold;
  const double irregular = std::clamp(prm.irregularity, 0.0, 2.0);
  GradientNoise3 breakup(seed ^ 0xb1ea7ULL), wobble(seed ^ 0x3a0bb1eULL);
  const Eigen::Vector3d offset = traits.pattern_offset;
  Eigen::VectorXd disp(nv);
  for (Eigen::Index v = 0; v < nv; ++v) {
    const Eigen::Vector3d q = oblique(at(pattern, int(v)) / wavelength) + offset;
    const double excess = std::max(0.0, f.compression[v] - threshold);
    double amp = depth * field_at(layout.depth_scale, v, 1.0) * (1 + traits.asymmetry * field_at(layout.side, v, 0.0)) *
                 (1 - std::exp(-excess / std::max(prm.strain_saturation, 1e-9)));
    // Lines break off and change depth along their length: an amplitude
    // that falls to nothing over a few millimetres here and there (a
    // correlation length of about a wavelength; before, 2.5 wavelengths,
    // and the lines ran unbroken across the forehead).
    const double bs = 1.0 / (1.0 + 1.5 * (1 - std::min(irregular, 1.0)));
    const double b = breakup(q.x() * bs, q.y() * bs, q.z() * bs);
    amp *= std::clamp(0.75 + (0.6 + 0.5 * irregular) * b, 0.1 * (1 - std::min(irregular, 1.0)), 1.25);
    // Crests wobble about their lines by up to a quarter of a wavelength.
    // and their spacing drifts by about a quarter over a few lines.
    const double phase = f.phase[v] + irregular * (1.3 * wobble(0.9 * q.x() + 7.3, 0.9 * q.y(), 0.9 * q.z()) +
                                                   2.0 * wobble(0.4 * q.x() - 3.1, 0.4 * q.y() + 11.7, 0.4 * q.z()));
    const double u = 0.5 * (1 + std::cos(phase));
    const double ripple = amp * (0.3 - std::pow(u, sharp));
    // Where the face folds (a fold zone), the skin gives one crease along the
    // fold's line, with the skin beside it bulging a little: a smile's
    // nasolabial fold, not a row of ripples across the cheek.
    const double zone = field_at(layout.fold_zone, v, 0.0);
    const double crease = amp * prm.fold_depth * (0.15 - field_at(layout.fold_profile, v, 0.0));
    disp[v] = (1 - zone) * ripple + zone * crease;
  }
  return disp;
}

}  // namespace

Eigen::VectorXd static_detail(const Eigen::MatrixX3d& pattern, const WrinkleParams& prm, const SubjectTraits& traits) {
  // Two octaves of noise on the skin, the same point of skin at every frame;
  // it grows with age (age_effect).
  const uint64_t seed = prm.seed * 0x9e3779b97f4a7c15ull;
  GradientNoise3 detail(seed ^ 0xfeedULL);
  const double amplitude = prm.fine_detail * age_effect(traits.age).static_detail;
  const double fs = 1.0 / std::max(prm.fine_detail_size, 1e-9);
  const Eigen::Vector3d offset = 0.5 * traits.pattern_offset;
  Eigen::VectorXd d(pattern.rows());
  for (Eigen::Index v = 0; v < pattern.rows(); ++v) {
    // The second octave at 2/3 of the size, not 1/2: finer than that, a
    // face of the default resolution (2 mm between vertices) cannot hold it.
    const Eigen::Vector3d p = oblique(at(pattern, int(v)) * fs) + offset;
    d[v] = amplitude * (detail(p.x(), p.y(), p.z()) + 0.5 * detail(1.5 * p.x() + 17.1, 1.5 * p.y(), 1.5 * p.z()));
  }
  return d;
}

Eigen::VectorXd strain_wrinkles(const TriMesh& topology, const Eigen::MatrixX3d& p0, const Eigen::MatrixX3d& p1,
                                const WrinkleParams& prm, const SubjectTraits& traits, WrinkleFields* out_fields,
                                const SkinLayout& layout, const Eigen::MatrixX3d& pattern_expression) {
  WrinkleFields f = compression_field(topology, p0, p1, prm.smoothing_iterations);
  const Eigen::Index nv = f.compression.size();
  auto check = [&](Eigen::Index rows, const char* what) {
    if (rows != 0 && rows != nv)
      throw std::invalid_argument(std::string("wrinkles: the skin layout's ") + what + " has " + std::to_string(rows) +
                                  " rows for " + std::to_string(nv) + " vertices");
  };
  check(layout.pattern.rows(), "pattern");
  check(layout.depth_scale.size(), "depth_scale");
  check(layout.side.size(), "side");
  check(layout.fold_zone.size(), "fold_zone");
  check(layout.fold_profile.size(), "fold_profile");
  const Eigen::MatrixX3d& pattern = layout.pattern.rows() ? layout.pattern : p0;
  const auto nb = neighbours_of(topology);
  const uint64_t seed = prm.seed * 0x9e3779b97f4a7c15ull;
  align_directions(f, nb, prm.strain_threshold);
  const double wavelength = std::max(prm.wavelength * traits.wavelength, 1e-6);
  Eigen::Vector3d origin = pattern.colwise().mean().transpose();
  if (layout.origin) origin = *layout.origin;
  // Where the crests lie: from the pattern's own compression under the same
  // expression when it is given (the mean face: the same lines on every
  // face, as a point of skin folds where it folds), else from the subject's.
  // A subject's own directions turned its crests about the origin: a few
  // degrees moved lines 5 cm away by a wavelength, and the mean of other
  // people's wrinkles kept 0.28 of a new person's depth.
  if (pattern_expression.rows() && layout.pattern.rows()) {
    check(pattern_expression.rows(), "pattern expression");
    WrinkleFields pf = compression_field(topology, layout.pattern, pattern_expression, prm.smoothing_iterations);
    align_directions(pf, nb, prm.strain_threshold);
    f.phase = crest_phase(pf, nb, layout.pattern, pattern, origin, traits.pattern_offset, wavelength, prm.strain_threshold,
                          std::clamp(prm.irregularity, 0.0, 2.0), seed);
  } else {
    f.phase = crest_phase(f, nb, p0, pattern, origin, traits.pattern_offset, wavelength, prm.strain_threshold,
                          std::clamp(prm.irregularity, 0.0, 2.0), seed);
  }
  Eigen::VectorXd disp = furrow_displacement(f, pattern, layout, prm, traits, wavelength, seed);
  disp += static_detail(pattern, prm, traits);
  if (out_fields) *out_fields = std::move(f);
  return disp;
}

}  // namespace furrow
