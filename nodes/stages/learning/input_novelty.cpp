#include "nodes/stages/learning/input_novelty.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace furrow {
namespace {

double nearest_distance(const Eigen::MatrixXf& reference, const Eigen::VectorXf& x, Eigen::Index skip = -1) {
  double best = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < reference.rows(); ++i)
    if (i != skip) best = std::min(best, double((reference.row(i).transpose() - x).squaredNorm()));
  return std::sqrt(best);
}

// RMS of the identity's standardised components (z: a standardised input).
double identity_rms(const Eigen::VectorXf& z, int identity_count) {
  return std::sqrt(double(z.head(identity_count).squaredNorm()) / identity_count);
}

// The q-quantile of v (sorted in place), the value at or below it.
double quantile(std::vector<double>& v, double q) {
  std::sort(v.begin(), v.end());
  return v[std::min(v.size() - 1, size_t(std::floor(q * double(v.size() - 1))))];
}

}  // namespace

NoveltyModel fit_novelty(const Eigen::MatrixXf& features, int identity_count, bool has_age, const Eigen::VectorXf& mean,
                         const Eigen::VectorXf& sd) {
  const int age_cols = has_age ? 1 : 0;
  if (features.rows() < 2 || identity_count < 0 || identity_count + age_cols > features.cols() || mean.size() != features.cols() ||
      sd.size() != features.cols())
    throw std::invalid_argument("novelty: features and their standardisation disagree in size");
  NoveltyModel m;
  m.identity_count = identity_count, m.has_age = has_age;
  m.expression_count = int(features.cols()) - identity_count - age_cols;
  m.mean = mean, m.sd = sd;
  const Eigen::MatrixXf z = (features.rowwise() - mean.transpose()).array().rowwise() / sd.transpose().array();
  double id_max = 0;
  for (Eigen::Index i = 0; i < z.rows() && identity_count > 0; ++i) id_max = std::max(id_max, identity_rms(z.row(i).transpose(), identity_count));
  m.identity_limit = 1.5 * std::max(id_max, 1.0);
  // Every frame, or an even spread of them past kNoveltyReference.
  const Eigen::Index n = z.rows(), keep = std::min<Eigen::Index>(n, kNoveltyReference);
  m.expressions.resize(keep, m.expression_count);
  for (Eigen::Index k = 0; k < keep; ++k) m.expressions.row(k) = z.row(k * n / keep).tail(m.expression_count);
  std::vector<double> d(static_cast<size_t>(keep), 0.0);
  for (Eigen::Index k = 0; k < keep; ++k) d[size_t(k)] = nearest_distance(m.expressions, m.expressions.row(k).transpose(), k);
  m.expression_limit = 1.5 * std::max(quantile(d, 0.995), 0.25);  // a floor: repeated frames lie at distance 0
  if (has_age) {
    const Eigen::VectorXf age = features.col(identity_count);
    m.age_min = age.minCoeff(), m.age_max = age.maxCoeff();
  }
  return m;
}

double calibrate_novelty(NoveltyModel& m, const Eigen::MatrixXf& features, double false_warning_rate, double margin) {
  if (m.empty() || features.rows() == 0) return 0;
  if (features.cols() != m.mean.size())
    throw std::invalid_argument(fmt::format("novelty: {} calibration inputs for a model of {}", features.cols(), m.mean.size()));
  // The scores themselves: identity RMS and the nearest-expression
  // distance (score_novelty gives it over the current limit).
  std::vector<double> identity, expression;
  double warned = 0;
  for (Eigen::Index i = 0; i < features.rows(); ++i) {
    const Novelty n = score_novelty(m, features.row(i).transpose());
    warned += n.unusual ? 1 : 0;
    if (m.identity_count > 0) identity.push_back(n.identity);
    if (m.expression_count > 0 && m.expressions.rows() > 0) expression.push_back(n.expression * m.expression_limit);
  }
  if (!identity.empty()) m.identity_limit = std::max(m.identity_limit, margin * quantile(identity, 1 - false_warning_rate));
  if (!expression.empty()) m.expression_limit = std::max(m.expression_limit, margin * quantile(expression, 1 - false_warning_rate));
  return warned / double(features.rows());
}

Novelty score_novelty(const NoveltyModel& m, const Eigen::VectorXf& x) {
  Novelty r;
  if (m.empty()) return r;
  if (x.size() != m.mean.size())
    throw std::invalid_argument(fmt::format("novelty: {} inputs for a model of {}", x.size(), m.mean.size()));
  const Eigen::VectorXf z = (x - m.mean).array() / m.sd.array();
  std::vector<std::string> unusual;
  if (m.identity_count > 0) {
    const Eigen::VectorXf id = z.head(m.identity_count);
    r.identity = identity_rms(z, m.identity_count);
    if (r.identity > m.identity_limit) {
      std::vector<int> order(size_t(m.identity_count));
      std::iota(order.begin(), order.end(), 0);
      std::sort(order.begin(), order.end(), [&](int a, int b) { return std::abs(id[a]) > std::abs(id[b]); });
      std::string parts;
      for (size_t k = 0; k < std::min<size_t>(3, order.size()); ++k)
        parts += fmt::format("{}{} at {:+.1f} SD", k ? ", " : "", order[k], id[order[k]]);
      unusual.push_back(fmt::format("the identity (RMS {:.1f} SD over its {} components, above {:.1f}; furthest: {})", r.identity,
                                    m.identity_count, m.identity_limit, parts));
    }
  }
  if (m.expression_count > 0 && m.expressions.rows() > 0) {
    r.expression = nearest_distance(m.expressions, z.tail(m.expression_count)) / m.expression_limit;
    if (r.expression > 1)
      unusual.push_back(fmt::format("the expression ({:.1f} times further from every trained expression than trained ones lie "
                                    "from each other: a combination never captured?)",
                                    r.expression));
  }
  if (m.has_age) {
    const double age = x[m.identity_count];
    r.age_outside = std::max({0.0, m.age_min - age, age - m.age_max});
    if (r.age_outside > m.age_margin)
      unusual.push_back(fmt::format("the age ({:.0f} years, trained {:.0f} to {:.0f})", age, m.age_min, m.age_max));
  }
  r.score = std::max({m.identity_limit > 0 ? r.identity / m.identity_limit : 0.0, r.expression,
                      m.has_age ? r.age_outside / std::max(m.age_margin, 1e-9) : 0.0});
  r.unusual = !unusual.empty();
  for (size_t k = 0; k < unusual.size(); ++k) r.why += (k ? "; " : "") + unusual[k];
  return r;
}

}  // namespace furrow
