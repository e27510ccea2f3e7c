#include "plugins/mapops/map_ops.h"

#include <algorithm>
#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>
#include <string>

namespace furrow::mapops {

namespace {
cv::Mat as_mat(const Map& m) { return cv::Mat(m.rows, m.cols, CV_32F, const_cast<float*>(m.data.data())); }
cv::Mat mask_weights(const Map& m) {
  cv::Mat w(m.rows, m.cols, CV_32F);
  for (int i = 0; i < m.rows * m.cols; ++i) w.at<float>(i) = m.mask.empty() || m.mask[size_t(i)] ? 1.f : 0.f;
  return w;
}
}  // namespace

Map gaussian_blur(const Map& in, double sigma) {
  if (sigma < 0) throw std::invalid_argument("gaussian_blur: sigma must be >= 0");
  Map out = in;
  if (sigma == 0 || in.rows == 0) return out;
  int k = 2 * int(std::ceil(3 * sigma)) + 1;
  cv::Mat w = mask_weights(in);
  cv::Mat num = as_mat(in).mul(w), den;
  cv::GaussianBlur(num, num, cv::Size(k, k), sigma, sigma, cv::BORDER_REFLECT);
  cv::GaussianBlur(w, den, cv::Size(k, k), sigma, sigma, cv::BORDER_REFLECT);
  for (int i = 0; i < in.rows * in.cols; ++i) {
    bool valid = in.mask.empty() || in.mask[size_t(i)];
    float d = den.at<float>(i);
    out.data[size_t(i)] = valid && d > 1e-12f ? num.at<float>(i) / d : in.data[size_t(i)];
  }
  return out;
}

Map resize(const Map& in, int rows, int cols) {
  if (rows <= 0 || cols <= 0) throw std::invalid_argument("resize: target size must be positive");
  Map out;
  out.rows = rows;
  out.cols = cols;
  out.data.resize(size_t(rows) * size_t(cols));
  cv::Mat dst(rows, cols, CV_32F, out.data.data());
  bool shrink = rows < in.rows || cols < in.cols;
  cv::resize(as_mat(in), dst, cv::Size(cols, rows), 0, 0, shrink ? cv::INTER_AREA : cv::INTER_LINEAR);
  if (!in.mask.empty()) {
    out.mask.resize(out.data.size());
    cv::Mat src(in.rows, in.cols, CV_8U, const_cast<uint8_t*>(in.mask.data())), m(rows, cols, CV_8U, out.mask.data());
    cv::resize(src, m, cv::Size(cols, rows), 0, 0, cv::INTER_NEAREST);
  }
  return out;
}

Map difference(const Map& a, const Map& b, bool absolute) {
  if (a.rows != b.rows || a.cols != b.cols)
    throw std::invalid_argument("difference: sizes differ (" + std::to_string(a.rows) + "x" + std::to_string(a.cols) +
                                " vs " + std::to_string(b.rows) + "x" + std::to_string(b.cols) + ")");
  Map out = a;
  for (size_t i = 0; i < a.data.size(); ++i) {
    float d = a.data[i] - b.data[i];
    out.data[i] = absolute ? std::abs(d) : d;
  }
  if (!b.mask.empty()) {
    if (out.mask.empty()) out.mask = b.mask;
    else
      for (size_t i = 0; i < out.mask.size(); ++i) out.mask[i] = out.mask[i] && b.mask[i];
  }
  return out;
}

Stats statistics(const Map& in, bool absolute) {
  std::vector<double> xs;
  xs.reserve(in.data.size());
  for (size_t i = 0; i < in.data.size(); ++i)
    if ((in.mask.empty() || in.mask[i]) && std::isfinite(in.data[i])) xs.push_back(absolute ? std::abs(in.data[i]) : in.data[i]);
  Stats s;
  s.count = double(xs.size());
  if (xs.empty()) return s;
  double sum = 0, sq = 0;
  for (double x : xs) { sum += x; sq += x * x; }
  s.mean = sum / s.count;
  double var = 0;
  for (double x : xs) var += (x - s.mean) * (x - s.mean);
  s.sd = xs.size() > 1 ? std::sqrt(var / (s.count - 1)) : 0;
  s.rms = std::sqrt(sq / s.count);
  auto [lo, hi] = std::minmax_element(xs.begin(), xs.end());
  s.min = *lo;
  s.max = *hi;
  size_t n = xs.size();
  std::nth_element(xs.begin(), xs.begin() + long(n / 2), xs.end());
  double upper = xs[n / 2];
  if (n % 2) s.median = upper;
  else s.median = 0.5 * (upper + *std::max_element(xs.begin(), xs.begin() + long(n / 2)));
  return s;
}

}  // namespace furrow::mapops
