#include "nodes/stages/wrinkles/wrinkle_realism.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "nodes/stages/face_model/face_regions.h"

namespace furrow {
namespace {

// The displacement and region weights on a frontal grid of the rest face.
struct FrontalGrid {
  int rows = 0, cols = 0;
  std::vector<double> value;                 // rows × cols
  std::vector<uint8_t> mask;                 // covered texels
  std::vector<std::vector<double>> regions;  // per region, rows × cols
  size_t at(int r, int c) const { return size_t(r) * size_t(cols) + size_t(c); }
};

FrontalGrid resample(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest, const FaceRegions& reg,
                     const Eigen::VectorXd& d, double texel_units) {
  // Grid coordinates in the positions' units; the frame's axes as given.
  const Eigen::MatrixX2d xy = reg.frame * reg.iod;
  const Eigen::Vector2d lo = xy.colwise().minCoeff().transpose(), hi = xy.colwise().maxCoeff().transpose();
  FrontalGrid g;
  g.cols = int(std::ceil((hi.x() - lo.x()) / texel_units)) + 1;
  g.rows = int(std::ceil((hi.y() - lo.y()) / texel_units)) + 1;
  if (size_t(g.rows) * size_t(g.cols) > 64'000'000) throw std::invalid_argument("wrinkle realism: the face is too large for the grid");
  const size_t n = size_t(g.rows) * size_t(g.cols);
  g.value.assign(n, 0);
  g.mask.assign(n, 0);
  g.regions.assign(reg.names.size(), std::vector<double>(n, 0));
  std::vector<double> depth(n, -std::numeric_limits<double>::infinity());
  // Depth toward the viewer (the frame's z): where the surface overlaps
  // itself in the frontal view (the nose's sides), the front one is kept.
  const Eigen::VectorXd z = (rest.rowwise() - reg.origin.transpose()) * reg.axes.col(2);
  for (Eigen::Index f = 0; f < F.rows(); ++f) {
    const int v[3] = {F(f, 0), F(f, 1), F(f, 2)};
    Eigen::Vector2d p[3];
    for (int k = 0; k < 3; ++k) p[k] = (xy.row(v[k]).transpose() - lo) / texel_units;
    const double area = (p[1] - p[0]).x() * (p[2] - p[0]).y() - (p[1] - p[0]).y() * (p[2] - p[0]).x();
    if (std::abs(area) <= 1e-12) continue;  // edge-on
    const int c0 = std::max(0, int(std::floor(std::min({p[0].x(), p[1].x(), p[2].x()})))),
              c1 = std::min(g.cols - 1, int(std::ceil(std::max({p[0].x(), p[1].x(), p[2].x()})))),
              r0 = std::max(0, int(std::floor(std::min({p[0].y(), p[1].y(), p[2].y()})))),
              r1 = std::min(g.rows - 1, int(std::ceil(std::max({p[0].y(), p[1].y(), p[2].y()}))));
    for (int r = r0; r <= r1; ++r)
      for (int c = c0; c <= c1; ++c) {
        const Eigen::Vector2d s(c, r);
        const double b1 = ((s - p[0]).x() * (p[2] - p[0]).y() - (s - p[0]).y() * (p[2] - p[0]).x()) / area;
        const double b2 = ((p[1] - p[0]).x() * (s - p[0]).y() - (p[1] - p[0]).y() * (s - p[0]).x()) / area;
        const double b0 = 1 - b1 - b2;
        if (b0 < -1e-9 || b1 < -1e-9 || b2 < -1e-9) continue;
        const size_t i = g.at(r, c);
        const double zi = b0 * z[v[0]] + b1 * z[v[1]] + b2 * z[v[2]];
        if (zi < depth[i]) continue;
        depth[i] = zi;
        g.mask[i] = 1;
        g.value[i] = b0 * d[v[0]] + b1 * d[v[1]] + b2 * d[v[2]];
        for (size_t k = 0; k < reg.names.size(); ++k)
          g.regions[k][i] = b0 * reg.weights(v[0], Eigen::Index(k)) + b1 * reg.weights(v[1], Eigen::Index(k)) +
                            b2 * reg.weights(v[2], Eigen::Index(k));
      }
  }
  return g;
}

// Separable Gaussian blur of `v` where `mask` is set, normalised by the
// blurred mask (so the face's edge does not pull the blur toward zero).
std::vector<double> masked_blur(const FrontalGrid& g, const std::vector<double>& v, double sigma_texels) {
  const int radius = std::max(1, int(std::ceil(3 * sigma_texels)));
  std::vector<double> kernel(size_t(2 * radius + 1));
  for (int k = -radius; k <= radius; ++k) kernel[size_t(k + radius)] = std::exp(-0.5 * k * k / (sigma_texels * sigma_texels));
  const size_t n = v.size();
  std::vector<double> num(n), den(n);
  for (size_t i = 0; i < n; ++i) num[i] = g.mask[i] ? v[i] : 0, den[i] = g.mask[i];
  auto pass = [&](std::vector<double>& a, bool along_rows) {
    std::vector<double> out(n, 0);
    for (int r = 0; r < g.rows; ++r)
      for (int c = 0; c < g.cols; ++c) {
        double s = 0;
        for (int k = -radius; k <= radius; ++k) {
          const int rr = along_rows ? r : r + k, cc = along_rows ? c + k : c;
          if (rr < 0 || rr >= g.rows || cc < 0 || cc >= g.cols) continue;
          s += kernel[size_t(k + radius)] * a[g.at(rr, cc)];
        }
        out[g.at(r, c)] = s;
      }
    a.swap(out);
  };
  pass(num, true), pass(num, false), pass(den, true), pass(den, false);
  std::vector<double> out(n, 0);
  for (size_t i = 0; i < n; ++i) out[i] = den[i] > 1e-9 ? num[i] / den[i] : 0;
  return out;
}

// The lines' spacing: the first peak of the autocorrelation down the
// columns (lines run across), over texels inside the region.
double vertical_spacing(const FrontalGrid& g, const std::vector<double>& detail, const std::vector<uint8_t>& inside,
                        int min_lag, int max_lag) {
  std::vector<double> sum(size_t(max_lag + 2), 0), count(size_t(max_lag + 2), 0);
  for (int c = 0; c < g.cols; ++c)
    for (int r = 0; r < g.rows; ++r) {
      if (!inside[g.at(r, c)]) continue;
      for (int lag = 0; lag <= max_lag + 1 && r + lag < g.rows; ++lag) {
        if (!inside[g.at(r + lag, c)]) break;
        sum[size_t(lag)] += detail[g.at(r, c)] * detail[g.at(r + lag, c)];
        count[size_t(lag)] += 1;
      }
    }
  if (count[0] == 0 || sum[0] <= 0) return std::numeric_limits<double>::quiet_NaN();
  std::vector<double> rho(sum.size(), 0);
  for (size_t k = 0; k < sum.size(); ++k) rho[k] = count[k] > 0 ? (sum[k] / count[k]) / (sum[0] / count[0]) : 0;
  // The first local maximum past the first zero crossing.
  size_t k = 1;
  while (k + 1 < rho.size() && rho[k] > 0) ++k;
  size_t best = 0;
  for (; k + 1 < rho.size(); ++k)
    if (int(k) >= min_lag && rho[k] > 0 && rho[k] >= rho[k - 1] && rho[k] >= rho[k + 1]) {
      best = k;
      break;
    }
  if (best == 0) return std::numeric_limits<double>::quiet_NaN();
  // Parabolic refinement of the peak.
  const double a = rho[best - 1], b = rho[best], c = rho[best + 1];
  const double den = a - 2 * b + c;
  return double(best) + (std::abs(den) > 1e-12 ? 0.5 * (a - c) / den : 0.0);
}

// Pearson correlation of the detail with itself `shift` texels along the rows.
double shifted_correlation(const FrontalGrid& g, const std::vector<double>& detail, const std::vector<uint8_t>& inside, int shift) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0, n = 0;
  for (int r = 0; r < g.rows; ++r)
    for (int c = 0; c + shift < g.cols; ++c) {
      const size_t i = g.at(r, c), j = g.at(r, c + shift);
      if (!inside[i] || !inside[j]) continue;
      const double a = detail[i], b = detail[j];
      sa += a, sb += b, saa += a * a, sbb += b * b, sab += a * b, n += 1;
    }
  if (n < 2) return std::numeric_limits<double>::quiet_NaN();
  const double cov = sab / n - sa / n * sb / n, va = saa / n - sa * sa / n / n, vb = sbb / n - sb * sb / n / n;
  return va > 0 && vb > 0 ? cov / std::sqrt(va * vb) : std::numeric_limits<double>::quiet_NaN();
}

}  // namespace

WrinkleRealism measure_wrinkle_realism(const Eigen::MatrixX3i& F, const Eigen::MatrixX3d& rest, const std::vector<int>& landmarks,
                                       const Eigen::VectorXd& displacement, double mm_per_unit, const RealismOptions& o) {
  if (displacement.size() != rest.rows())
    throw std::invalid_argument("wrinkle realism: " + std::to_string(displacement.size()) + " displacements for " +
                                std::to_string(rest.rows()) + " vertices");
  if (!(mm_per_unit > 0) || !(o.texel_mm > 0)) throw std::invalid_argument("wrinkle realism: units and texel size must be positive");
  const FaceRegions reg = face_regions(rest, landmarks);
  const double texel_units = o.texel_mm / mm_per_unit;
  const FrontalGrid g = resample(F, rest, reg, displacement * mm_per_unit, texel_units);
  const std::vector<double> low = masked_blur(g, g.value, o.band_sigma_mm / o.texel_mm);
  std::vector<double> detail(g.value.size(), 0);
  double all = 0, covered = 0;
  for (size_t i = 0; i < detail.size(); ++i)
    if (g.mask[i]) detail[i] = g.value[i] - low[i], all += detail[i] * detail[i], covered += 1;
  WrinkleRealism out;
  out.face_rms_mm = covered > 0 ? std::sqrt(all / covered) : 0;
  for (size_t k = 0; k < reg.names.size(); ++k) {
    double s = 0, w = 0;
    for (size_t i = 0; i < detail.size(); ++i)
      if (g.mask[i]) s += g.regions[k][i] * detail[i] * detail[i], w += g.regions[k][i];
    out.region_rms_mm[reg.names[k]] = w > 0 ? std::sqrt(s / w) : 0;
  }
  const size_t forehead = size_t(reg.index("forehead"));
  std::vector<uint8_t> inside(detail.size(), 0);
  for (size_t i = 0; i < detail.size(); ++i) inside[i] = g.mask[i] && g.regions[forehead][i] >= 0.5;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (out.region_rms_mm["forehead"] < 0.01) {
    out.forehead_spacing_mm = out.forehead_regularity = nan;
    return out;
  }
  out.forehead_spacing_mm = o.texel_mm * vertical_spacing(g, detail, inside, int(std::lround(o.min_spacing_mm / o.texel_mm)),
                                                          int(std::lround(o.max_spacing_mm / o.texel_mm)));
  out.forehead_regularity = shifted_correlation(g, detail, inside, int(std::lround(o.shift_mm / o.texel_mm)));
  return out;
}

}  // namespace furrow
