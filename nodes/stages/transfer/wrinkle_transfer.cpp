#include "nodes/stages/transfer/wrinkle_transfer.h"

#include <fmt/format.h>

#include <cmath>
#include <random>

#include "base/geometry/surface_locator.h"
#include "base/geometry/unit_ratio.h"
#include "base/geometry/vertex_normals.h"
#include "base/geometry/surface_low_pass.h"

namespace furrow {

struct WrinkleTransfer::Impl {
  Eigen::MatrixX3i target_F, reference_F;
  Eigen::MatrixX3d target_neutral;
  std::vector<SurfacePoint> anchors;  // per target vertex, where it sits on the reference
  // Per target vertex: the reference says nothing reliable about wrinkles
  // there (its anchor lies past the reference's border or on a triangle
  // touching it; see the constructor).
  std::vector<uint8_t> outside;
  std::vector<std::pair<int, SurfacePoint>> reference_on_target;  // covered reference vertices on the registered target
  RegistrationReport report;
  double units = 1;  // reference units per target unit (100: the target in m, the reference in cm)
  std::unique_ptr<DeformationTransfer> solver;
  Eigen::MatrixX3d reference_neutral;
  std::unique_ptr<SurfaceLocator> reference_surface;  // for putting jittered points back on it
  double orientation = 1;  // +1 when the target's normals face as the reference's, -1 when its winding is the other way
  std::unique_ptr<SurfaceLowPass> low_pass;  // keep_reference_low_frequencies
  Eigen::VectorXd said;                      // 1 where the reference says something (not outside), 0 elsewhere
  Eigen::VectorXd said_gain;                 // 1 / low-pass of `said` (normalised filtering), fading where that is under 0.5
};

namespace {
// The surface points on another shape of the reference mesh (or any
// per-vertex rows of it, e.g. its normals, interpolated there).
Eigen::MatrixX3d placed(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& shape, const std::vector<SurfacePoint>& points) {
  Eigen::MatrixX3d out(Eigen::Index(points.size()), 3);
  for (size_t i = 0; i < points.size(); ++i) out.row(Eigen::Index(i)) = point_on(F, shape, points[i]).transpose();
  return out;
}
}  // namespace

WrinkleTransfer::WrinkleTransfer(const Eigen::MatrixX3i& tF, const Eigen::MatrixX3d& tN, const Eigen::MatrixX3i& rF,
                                 const Eigen::MatrixX3d& rN, const std::vector<std::pair<int, int>>& markers,
                                 const NonRigidIcpOptions& registration)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.target_F = tF, m.reference_F = rF, m.target_neutral = tN;
  const Registration r = register_nonrigid(tF, tN, rF, rN, markers, registration);
  m.report = r.report;
  m.units = unit_ratio(r.report.scale).ratio;
  m.reference_neutral = rN;
  m.reference_surface = std::make_unique<SurfaceLocator>(rF, rN);
  const SurfaceLocator& where = *m.reference_surface;
  m.anchors.resize(size_t(tN.rows()));
  for (Eigen::Index i = 0; i < tN.rows(); ++i) m.anchors[size_t(i)] = where.closest(r.positions.row(i).transpose());
  // The reference's wrinkles along its border (the face's outline, the eye
  // and mouth openings) come from the map's border texels, which are
  // extrapolated: target triangles anchored there get no wrinkle. Only
  // dropping those anchored past the border left ICT's squint with a broad
  // red/blue wash from the reference's eye openings (wrinkle error at the
  // reference's vertices 2.0e-3 cm against 1.5e-3 with the border band out).
  m.outside.assign(size_t(tN.rows()), 0);
  for (size_t i = 0; i < m.anchors.size(); ++i) m.outside[i] = where.touches_border(m.anchors[i]);
  // Where each reference vertex sits on the registered target, for
  // compare_on_reference: those beyond the target's border, or off its
  // surface, are not covered.
  const SurfaceLocator on_target(tF, r.positions);
  Eigen::Vector3d lo = rN.colwise().minCoeff().transpose(), hi = rN.colwise().maxCoeff().transpose();
  const double off_surface = 0.01 * (hi - lo).norm();
  for (Eigen::Index v = 0; v < rN.rows(); ++v) {
    const SurfacePoint s = on_target.closest(rN.row(v).transpose());
    if (!s.beyond_border && (s.point - rN.row(v).transpose()).norm() < off_surface) m.reference_on_target.emplace_back(int(v), s);
  }
  m.solver = std::make_unique<DeformationTransfer>(tF, tN);
  // Which way the target's triangles wind against the reference's: its
  // registered shape's normals against the reference's at the same points.
  const Eigen::MatrixX3d registered_normals = vertex_normals(tF, r.positions);
  const Eigen::MatrixX3d reference_normals = placed(rF, vertex_normals(rF, rN), m.anchors);
  double agree = 0;
  for (size_t i = 0; i < m.anchors.size(); ++i)
    if (!m.outside[i]) agree += reference_normals.row(Eigen::Index(i)).dot(registered_normals.row(Eigen::Index(i)));
  m.orientation = agree < 0 ? -1.0 : 1.0;
}

void WrinkleTransfer::keep_reference_low_frequencies(double length) {
  if (!(length >= 0)) throw std::invalid_argument(fmt::format("wrinkle transfer: low-frequency length {} is negative", length));
  Impl& m = *impl_;
  m.low_pass = length > 0 ? std::make_unique<SurfaceLowPass>(m.target_F, m.target_neutral, length / m.units) : nullptr;
  if (!m.low_pass) return;
  m.said.resize(Eigen::Index(m.outside.size()));
  for (size_t i = 0; i < m.outside.size(); ++i) m.said[Eigen::Index(i)] = m.outside[i] ? 0.0 : 1.0;
  const Eigen::VectorXd share = m.low_pass->apply(m.said);
  m.said_gain = share.cwiseQuotient(share.cwiseMax(0.5).cwiseAbs2());  // 1/s from s = 0.5 up, s/0.25 below: continuous
}

double WrinkleTransfer::reference_low_frequency_length() const {
  return impl_->low_pass ? impl_->low_pass->length() * impl_->units : 0.0;
}

Eigen::VectorXd WrinkleTransfer::reference_wrinkle(const Eigen::MatrixX3d& ref_e, const Eigen::MatrixX3d& ref_ew,
                                                   const std::vector<SurfacePoint>* anchors) const {
  const Impl& m = *impl_;
  if (ref_e.rows() != ref_ew.rows() || ref_e.rows() != m.reference_neutral.rows())
    throw std::invalid_argument(fmt::format("reference wrinkle: the reference's shapes have {} and {} vertices, its neutral {}", ref_e.rows(),
                                            ref_ew.rows(), m.reference_neutral.rows()));
  if (anchors && anchors->size() != m.anchors.size()) throw std::invalid_argument("reference wrinkle: anchors for another target");
  const std::vector<SurfacePoint>& here = anchors ? *anchors : m.anchors;
  const Eigen::MatrixX3d offsets = placed(m.reference_F, ref_ew - ref_e, here);
  const Eigen::MatrixX3d normals = placed(m.reference_F, vertex_normals(m.reference_F, ref_e), here);
  Eigen::VectorXd d = Eigen::VectorXd::Zero(Eigen::Index(here.size()));
  for (Eigen::Index i = 0; i < d.size(); ++i) {
    const double n = normals.row(i).norm();
    if (!m.outside[size_t(i)] && n > 0) d[i] = m.orientation * offsets.row(i).dot(normals.row(i)) / (n * m.units);
  }
  return d;
}

WrinkleTransfer::~WrinkleTransfer() = default;

const RegistrationReport& WrinkleTransfer::registration() const { return impl_->report; }

Eigen::MatrixX3d WrinkleTransfer::on_reference(const Eigen::MatrixX3d& shape) const {
  return placed(impl_->reference_F, shape, impl_->anchors);
}

WrinkleComparison& WrinkleComparison::operator+=(const WrinkleComparison& o) {
  error_sq += o.error_sq, reference_sq += o.reference_sq, cross += o.cross, samples += o.samples;
  return *this;
}
double WrinkleComparison::error_rms() const { return samples ? std::sqrt(error_sq / samples) : 0.0; }
double WrinkleComparison::reference_rms() const { return samples ? std::sqrt(reference_sq / samples) : 0.0; }
double WrinkleComparison::kept() const { return reference_sq > 0 ? cross / reference_sq : 0.0; }

WrinkleComparison WrinkleTransfer::compare_on_reference(const Eigen::VectorXd& target_wrinkle, const Eigen::MatrixX3d& ref_e,
                                                        const Eigen::MatrixX3d& ref_ew) const {
  const Impl& m = *impl_;
  if (target_wrinkle.size() != m.target_neutral.rows())
    throw std::invalid_argument(fmt::format("wrinkle comparison: {} target values for {} target vertices", target_wrinkle.size(),
                                            m.target_neutral.rows()));
  const Eigen::MatrixX3d normals = vertex_normals(m.reference_F, ref_e);
  WrinkleComparison c;
  for (const auto& [vertex, s] : m.reference_on_target) {
    const Eigen::Vector3i tri = m.target_F.row(s.triangle).transpose();
    const double target = s.barycentric[0] * target_wrinkle[tri[0]] + s.barycentric[1] * target_wrinkle[tri[1]] +
                          s.barycentric[2] * target_wrinkle[tri[2]];
    // The registration's similarity maps target units to reference units.
    const double reference = (ref_ew.row(vertex) - ref_e.row(vertex)).dot(normals.row(vertex)) / m.report.scale;
    c.error_sq += (target - reference) * (target - reference), c.reference_sq += reference * reference;
    c.cross += target * reference, c.samples += 1;
  }
  return c;
}

std::vector<SurfacePoint> WrinkleTransfer::jittered_anchors(double sigma, uint64_t seed) const {
  const Impl& m = *impl_;
  if (sigma <= 0) return m.anchors;
  // A smooth field: a few random plane waves per axis, about the face's
  // size over 1.5 to 4 in wavelength, scaled to RMS sigma.
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n01(0, 1);
  const Eigen::Vector3d lo = m.reference_neutral.colwise().minCoeff().transpose(), hi = m.reference_neutral.colwise().maxCoeff().transpose();
  const double size = (hi - lo).norm();
  struct Wave { Eigen::Vector3d k, amplitude; double phase; };
  std::vector<Wave> waves;
  for (int w = 0; w < 6; ++w) {
    Eigen::Vector3d dir(n01(rng), n01(rng), n01(rng));
    dir.normalize();
    const double wavelength = size / (1.5 + 2.5 * std::uniform_real_distribution<double>(0, 1)(rng));
    waves.push_back({dir * (2 * M_PI / wavelength), Eigen::Vector3d(n01(rng), n01(rng), n01(rng)),
                     std::uniform_real_distribution<double>(0, 2 * M_PI)(rng)});
  }
  std::vector<Eigen::Vector3d> offsets(m.anchors.size());
  double sq = 0;
  for (size_t i = 0; i < m.anchors.size(); ++i) {
    Eigen::Vector3d d = Eigen::Vector3d::Zero();
    for (const Wave& w : waves) d += w.amplitude * std::sin(w.k.dot(m.anchors[i].point) + w.phase);
    d -= d.dot(m.anchors[i].normal) * m.anchors[i].normal;  // along the surface: a registration slides
    offsets[i] = d, sq += d.squaredNorm();
  }
  const double scale = sq > 0 ? sigma / std::sqrt(sq / double(m.anchors.size())) : 0.0;
  std::vector<SurfacePoint> out = m.anchors;
  for (size_t i = 0; i < out.size(); ++i) {
    if (m.outside[i]) continue;  // past the border the reference says nothing anyway
    const SurfacePoint s = m.reference_surface->closest(m.anchors[i].point + scale * offsets[i]);
    if (s.found()) out[i] = s;
  }
  return out;
}

Eigen::MatrixX3d WrinkleTransfer::frame(const Eigen::MatrixX3d& target_e, const Eigen::MatrixX3d& ref_e, const Eigen::MatrixX3d& ref_ew,
                                        const TriangleTransforms& previous, double lambda, TriangleTransforms* realised,
                                        const std::vector<SurfacePoint>* anchors) const {
  const Impl& m = *impl_;
  if (target_e.rows() != m.target_neutral.rows())
    throw std::invalid_argument(fmt::format("wrinkle transfer: the target frame has {} vertices, its neutral {}", target_e.rows(),
                                            m.target_neutral.rows()));
  if (ref_e.rows() != ref_ew.rows())
    throw std::invalid_argument(fmt::format("wrinkle transfer: the reference's coarse shape has {} vertices, its wrinkled one {}",
                                            ref_e.rows(), ref_ew.rows()));
  if (anchors && anchors->size() != m.anchors.size()) throw std::invalid_argument("wrinkle transfer: anchors for another target");
  const std::vector<SurfacePoint>& here = anchors ? *anchors : m.anchors;
  const Eigen::MatrixX3d hat_e = placed(m.reference_F, ref_e, here), hat_ew = placed(m.reference_F, ref_ew, here);
  // M'_s. Target triangles whose corners land on one reference point (along
  // the border, where the target reaches past the reference) get no wrinkle.
  int collapsed = 0;
  TriangleTransforms wrinkles = deformation_gradients(m.target_F, hat_e, hat_ew, &collapsed);
  // Beyond the reference's border (a target with neck, ears or scalp) the
  // reference says nothing about wrinkles: its points there are squashed
  // onto the border, and their transforms would be noise; along the border
  // its map is extrapolated.
  for (size_t i = 0; i < wrinkles.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (m.outside[size_t(m.target_F(Eigen::Index(i), k))]) {
        wrinkles[i].setIdentity();
        break;
      }
  const TriangleTransforms pose = deformation_gradients(m.target_F, m.target_neutral, target_e);  // T'_n → T'_e
  // Eq. 15's term acts on the wrinkle transforms alone, so the coarse
  // motion of the target is not held back by the previous frame.
  const TriangleTransforms blended = temporally_blended(wrinkles, previous, lambda);
  TriangleTransforms want(wrinkles.size());
  for (size_t i = 0; i < want.size(); ++i) want[i] = blended[i] * pose[i];
  const int pin = m.solver->pinned()[0];
  Eigen::MatrixX3d x = m.solver->solve(want, target_e.row(pin));
  // Translation: the wrinkles' mean displacement, as the reference has it
  // (in its units, taken into the target's), over the vertices it says
  // something about.
  Eigen::RowVector3d want_mean = Eigen::RowVector3d::Zero(), have_mean = Eigen::RowVector3d::Zero();
  double inside = 0;
  for (Eigen::Index i = 0; i < x.rows(); ++i)
    if (!m.outside[size_t(i)]) want_mean += hat_ew.row(i) - hat_e.row(i), have_mean += x.row(i) - target_e.row(i), inside += 1;
  if (inside > 0) x.rowwise() += (want_mean / m.units - have_mean) / inside;
  if (m.low_pass) {
    // Below the low-pass's scale the displacement is the reference's own,
    // above it Eq. 14's (keep_reference_low_frequencies says why).
    const Eigen::MatrixX3d n = vertex_normals(m.target_F, target_e);
    const Eigen::VectorXd solved = ((x - target_e).array() * n.array()).rowwise().sum();
    // Where the reference says nothing (outside: its 0 there is no value),
    // the difference is left out of the filter and the filter normalised by
    // the share of vertices it did take (normalised convolution): a zero
    // band along the border would otherwise pull its surroundings towards
    // zero. Far past the border the correction fades with that share.
    const Eigen::VectorXd difference = m.said.cwiseProduct(reference_wrinkle(ref_e, ref_ew, &here) - solved);
    const Eigen::VectorXd correction = m.low_pass->apply(difference).cwiseProduct(m.said_gain);
    x += correction.asDiagonal() * n;
  }
  if (realised) {
    *realised = deformation_gradients(m.target_F, m.target_neutral, x);
    for (size_t i = 0; i < realised->size(); ++i) (*realised)[i] = (*realised)[i] * pose[i].inverse();
  }
  return x;
}

}  // namespace furrow
