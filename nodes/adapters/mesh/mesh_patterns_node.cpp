// mesh.patterns: whether results differ from each other as their truths do
// (different faces with the same expression get distinct wrinkles, the
// paper's Fig. 10), and whether each result is closer to its own truth than
// to the others'.
#include <cmath>
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"
#include "nodes/values/mesh.h"
#include "nodes/values/mesh_properties.h"

namespace furrow {

namespace {

double rms_between(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::sqrt((a - b).squaredNorm() / double(std::max<Eigen::Index>(a.size(), 1)));
}

std::vector<Eigen::VectorXd> properties(const Sequence& s, const std::string& name, const char* port) {
  std::vector<Eigen::VectorXd> out;
  for (size_t i = 0; i < s.size(); ++i) {
    out.push_back(frame_scalar_property(s, i, name, port));
    if (out.back().size() != out.front().size())
      throw std::runtime_error(fmt::format("input '{}' frame {} has {} vertices, frame 0 {}", port, i, out.back().size(), out.front().size()));
  }
  return out;
}

}  // namespace

namespace {

struct MeshPatternsOptions {
  std::string property = "displacement";
  std::string truth_property = "displacement";
  int64_t group_stride = 1;
};

const ParamBinding<MeshPatternsOptions>& mesh_patterns_params() {
  static const auto b = ParamBinding<MeshPatternsOptions>()
                            .add("property", &MeshPatternsOptions::property, "the results' per-vertex scalar")
                            .add("truth_property", &MeshPatternsOptions::truth_property, "the truths' per-vertex scalar")
                            .add("group_stride", &MeshPatternsOptions::group_stride,
                                 "items i, j are compared for own_truth_closer when i ≡ j mod this (1: all)", 1, 1e9);
  return b;
}

}  // namespace

class MeshPatternsNode final : public Node {
  static constexpr In<Seq<Mesh>> kResults{"results"};
  static constexpr In<Seq<Mesh>> kTruths{"truths"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return mesh_patterns_params().declare(
        NodeSpec("mesh.patterns", "3",
                 "Whether results differ as their truths do: the Pearson correlation between the pairwise RMS "
                 "distances of the results and those of the truths (every pair i < j), and the fraction of results "
                 "closer (RMS) to their own truth than to every other truth of the same group (items i and j are of "
                 "a group when i and j leave the same remainder by `group_stride`: in a subject-major grid of M "
                 "expressions, stride M compares different subjects with the same expression).")
            .input(kResults, "the results, each with the property")
            .input(kTruths, "their truths, item by item")
            .output(kMetrics,
                    "pattern_correlation, own_truth_closer, pairs; pairs_apart (of the pairs i < j of a group, the "
                    "share where each result is closer to its own truth than to the other's) and group_pairs (how many); "
                    "per item own_distance_NNN (RMS to its own truth) and other_distance_NNN (to the nearest other truth "
                    "of its group)"));
  }
  void compute(ComputeContext& ctx) const override {
    const MeshPatternsOptions o = mesh_patterns_params().read(ctx.params());
    auto rs = ctx.in(kResults);
    auto ts = ctx.in(kTruths);
    if (rs->size() != ts->size())
      throw std::runtime_error(fmt::format("input 'results' has {} items, 'truths' {}", rs->size(), ts->size()));
    if (rs->size() < 2) throw std::runtime_error("input 'results' needs two items or more to compare");
    const auto r = properties(*rs, o.property, "results");
    const auto t = properties(*ts, o.truth_property, "truths");
    if (r.front().size() != t.front().size())
      throw std::runtime_error(fmt::format("results have {} vertices, truths {}", r.front().size(), t.front().size()));
    const size_t n = r.size(), stride = size_t(o.group_stride);
    double sx = 0, sy = 0, sxx = 0, syy = 0, sxy = 0, pairs = 0;
    for (size_t i = 0; i < n; ++i)
      for (size_t j = i + 1; j < n; ++j) {
        const double x = rms_between(r[i], r[j]), y = rms_between(t[i], t[j]);
        sx += x, sy += y, sxx += x * x, syy += y * y, sxy += x * y, pairs += 1;
      }
    const double cov = sxy / pairs - sx * sy / (pairs * pairs), vx = sxx / pairs - sx * sx / (pairs * pairs),
                 vy = syy / pairs - sy * sy / (pairs * pairs);
    auto m = std::make_shared<Metrics>();
    // Result i to truth j within a group, each once (-1: other groups).
    Eigen::MatrixXd d = Eigen::MatrixXd::Constant(Eigen::Index(n), Eigen::Index(n), -1);
    for (size_t i = 0; i < n; ++i)
      for (size_t j = 0; j < n; ++j)
        if (j % stride == i % stride) d(Eigen::Index(i), Eigen::Index(j)) = rms_between(r[i], t[j]);
    double closer = 0, compared = 0;
    for (size_t i = 0; i < n; ++i) {
      const double own = d(Eigen::Index(i), Eigen::Index(i));
      double nearest_other = 1e300;
      for (size_t j = 0; j < n; ++j)
        if (j != i && j % stride == i % stride) nearest_other = std::min(nearest_other, d(Eigen::Index(i), Eigen::Index(j)));
      if (nearest_other == 1e300) continue;
      closer += own < nearest_other ? 1 : 0, compared += 1;
      m->set(fmt::format("own_distance_{:03d}", i), own);
      m->set(fmt::format("other_distance_{:03d}", i), nearest_other);
    }
    // The pairs: i < j of a group where each result is closer to its own
    // truth than to the other's.
    double pairs_apart = 0, group_pairs = 0;
    for (Eigen::Index i = 0; i < Eigen::Index(n); ++i)
      for (Eigen::Index j = i + 1; j < Eigen::Index(n); ++j) {
        if (d(i, j) < 0) continue;
        group_pairs += 1;
        pairs_apart += d(i, i) < d(i, j) && d(j, j) < d(j, i);
      }
    if (group_pairs > 0) m->set("pairs_apart", pairs_apart / group_pairs), m->set("group_pairs", group_pairs);
    m->set("pattern_correlation", vx > 0 && vy > 0 ? cov / std::sqrt(vx * vy) : 0.0);
    if (compared > 0) m->set("own_truth_closer", closer / compared);
    m->set("pairs", pairs);
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(MeshPatternsNode);

}  // namespace furrow
