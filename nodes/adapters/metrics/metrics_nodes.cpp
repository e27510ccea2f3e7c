// Metrics utilities: summarise per-frame metrics over a sequence, and merge
// several metrics values into one under prefixes.
#include <algorithm>
#include <cmath>
#include <fmt/format.h>
#include <limits>
#include <map>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/metrics.h"
#include "graph/api/types/sequence.h"

namespace furrow {

namespace {

struct GatherMetricsOptions {
  std::vector<std::string> stats = {"mean", "sd", "min", "max", "median"};
  std::string bare = "";
  bool per_frame = false;
};

const ParamBinding<GatherMetricsOptions>& gather_metrics_params() {
  static const auto b =
      ParamBinding<GatherMetricsOptions>()
          .choices("stats", &GatherMetricsOptions::stats, {"mean", "sd", "min", "max", "median", "rms"}, "which statistics to report")
          .choice("bare", &GatherMetricsOptions::bare, {"", "mean", "sd", "min", "max", "median", "rms"},
                  "statistic also reported under the plain name ('' for none)")
          .add("per_frame", &GatherMetricsOptions::per_frame, "also every frame's value as NAME_NNN (frame number, from 000)");
  return b;
}

}  // namespace

class GatherMetricsNode final : public Node {
  static constexpr In<Seq<Metrics>> kFrames{"frames"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return gather_metrics_params().declare(
        NodeSpec("metrics.gather", "3",
                 "Summarises a sequence of per-frame metrics: for every name, its mean, sd, min, max, "
                 "median or rms (root mean square) over the frames (as NAME_mean, NAME_sd, ...), plus `frames`; "
                 "`bare` also reports one statistic under the plain NAME, and `per_frame` every frame's value "
                 "(NAME_000, NAME_001, ...).")
            .input(kFrames, "per-frame metrics")
            .output(kMetrics, "the summary"));
  }
  void compute(ComputeContext& ctx) const override {
    const GatherMetricsOptions o = gather_metrics_params().read(ctx.params());
    auto seq = ctx.in(kFrames);
    std::vector<std::string> order;
    std::map<std::string, std::vector<double>> by_name;
    for (size_t i = 0; i < seq->size(); ++i) {
      auto m = seq->item<Metrics>(i);
      for (auto& [name, v] : m->values) {
        if (!by_name.count(name)) order.push_back(name);
        by_name[name].push_back(v);
      }
    }
    auto out = std::make_shared<Metrics>();
    out->set("frames", double(seq->size()));
    for (auto& name : order) {
      auto& xs = by_name[name];
      double mean = 0;
      for (double x : xs) mean += x;
      mean /= double(xs.size());
      double var = 0;
      for (double x : xs) var += (x - mean) * (x - mean);
      double sd = xs.size() > 1 ? std::sqrt(var / double(xs.size() - 1)) : 0;
      std::vector<double> sorted = xs;
      std::sort(sorted.begin(), sorted.end());
      size_t n = sorted.size();
      double median = n % 2 ? sorted[n / 2] : 0.5 * (sorted[n / 2 - 1] + sorted[n / 2]);
      double squares = 0;
      for (double x : xs) squares += x * x;
      const double rms = std::sqrt(squares / double(n));
      auto stat = [&](const std::string& s) {
        if (s == "mean") return mean;
        if (s == "sd") return sd;
        if (s == "min") return sorted.front();
        if (s == "max") return sorted.back();
        if (s == "median") return median;
        if (s == "rms") return rms;
        throw std::runtime_error(fmt::format("unknown statistic '{}' (mean, sd, min, max, median, rms)", s));
      };
      const std::string& bare = o.bare;
      if (!bare.empty()) out->set(name, stat(bare));
      for (auto& s : o.stats) out->set(name + "_" + s, stat(s));
    }
    if (o.per_frame)
      for (size_t i = 0; i < seq->size(); ++i) {
        const auto frame = seq->item<Metrics>(i);  // held: its values are iterated
        for (auto& [name, v] : frame->values) out->set(fmt::format("{}_{:03d}", name, i), v);
      }
    ctx.out(kMetrics, std::move(out));
  }
};
FURROW_NODE(GatherMetricsNode);

class MergeMetricsNode final : public Node {
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return NodeSpec("metrics.merge", "2",
                    "Merges metrics values into one. Each input is named in the graph: a name ending in '_' is the "
                    "prefix of that input's metrics (in: {extended_: a.metrics} gives extended_rms), any other name "
                    "only labels it. A name two inputs give is an error naming both.")
        .named_inputs("metrics", "metrics to merge")
        .output(kMetrics, "all names, prefixed where their input's name says");
  }
  void compute(ComputeContext& ctx) const override {
    auto out = std::make_shared<Metrics>();
    std::map<std::string, std::string> given_by;  // merged name -> input port
    for (const std::string& port : ctx.input_ports()) {
      const std::string prefix = !port.empty() && port.back() == '_' ? port : "";
      for (auto& [name, v] : ctx.in<Metrics>(port)->values) {
        auto [it, fresh] = given_by.emplace(prefix + name, port);
        if (!fresh)
          throw std::invalid_argument(fmt::format("inputs '{}' and '{}' both give '{}': give one a prefix (a name ending in '_')",
                                                  it->second, port, prefix + name));
        out->set(prefix + name, v);
      }
    }
    ctx.out(kMetrics, std::move(out));
  }
};
FURROW_NODE(MergeMetricsNode);

// A metric a param names; the error lists those there are.
static double named_metric(const Metrics& m, const std::string& name, const char* param) {
  const double* v = m.find(name);
  if (v) return *v;
  std::string known;
  for (auto& [n, _] : m.values) known += (known.empty() ? "" : ", ") + n;
  throw std::runtime_error(fmt::format("param '{}': no metric '{}' (there are: {})", param, name, known));
}

namespace {

struct SelectMetricsOptions {
  std::vector<std::string> names = {};
};

const ParamBinding<SelectMetricsOptions>& select_metrics_params() {
  static const auto b =
      ParamBinding<SelectMetricsOptions>().add("names", &SelectMetricsOptions::names, "'name' or 'name=new_name' entries");
  return b;
}

}  // namespace

// The names a report promises (demo.yaml's metrics.json), out of the
// prefixed names a pipeline produces.
class SelectMetricsNode final : public Node {
  static constexpr In<Metrics> kMetrics{"metrics"};
  static constexpr Out<Metrics> kMetricsOut{"metrics"};

 public:
  static NodeSpec describe() {
    return select_metrics_params().declare(
        NodeSpec("metrics.select", "1",
                 "Picks metrics by name, optionally renaming them ('name' or 'name=new_name'), in the order given; "
                 "a name that is not there is an error listing those that are.")
            .input(kMetrics, "the metrics")
            .output(kMetricsOut, "the picked metrics"));
  }
  void compute(ComputeContext& ctx) const override {
    const SelectMetricsOptions o = select_metrics_params().read(ctx.params());
    auto in = ctx.in(kMetrics);
    auto out = std::make_shared<Metrics>();
    for (const std::string& entry : o.names) {
      const auto eq = entry.find('=');
      const std::string name = entry.substr(0, eq), as = eq == std::string::npos ? name : entry.substr(eq + 1);
      out->set(as, named_metric(*in, name, "names"));
    }
    ctx.out(kMetricsOut, std::move(out));
  }
};
FURROW_NODE(SelectMetricsNode);

namespace {

struct RatioMetricsOptions {
  std::string name = "ratio";
  std::string numerator = "";
  std::string denominator = "";
};

const ParamBinding<RatioMetricsOptions>& ratio_metrics_params() {
  static const auto b = ParamBinding<RatioMetricsOptions>()
                            .add("name", &RatioMetricsOptions::name, "the ratio's name")
                            .add("numerator", &RatioMetricsOptions::numerator, "the metric on top")
                            .add("denominator", &RatioMetricsOptions::denominator, "the metric below");
  return b;
}

}  // namespace

// One measurement relative to another (Eq. 15's jitter over Eq. 14's): what
// a figure's claim is stated in.
class RatioMetricsNode final : public Node {
  static constexpr In<Metrics> kMetrics{"metrics"};
  static constexpr Out<Metrics> kMetricsOut{"metrics"};

 public:
  static NodeSpec describe() {
    return ratio_metrics_params().declare(
        NodeSpec("metrics.ratio", "1",
                 "One metric over another, as a metric of its own; a name that is not there is an error listing those "
                 "that are, a zero denominator an error naming it.")
            .input(kMetrics, "the metrics")
            .output(kMetricsOut, "the ratio, named `name`"));
  }
  void compute(ComputeContext& ctx) const override {
    const RatioMetricsOptions o = ratio_metrics_params().read(ctx.params());
    auto in = ctx.in(kMetrics);
    const double top = named_metric(*in, o.numerator, "numerator");
    const double below = named_metric(*in, o.denominator, "denominator");
    if (below == 0) throw std::runtime_error("denominator '" + o.denominator + "' is 0");
    auto out = std::make_shared<Metrics>();
    out->set(o.name, top / below);
    ctx.out(kMetricsOut, std::move(out));
  }
};
FURROW_NODE(RatioMetricsNode);

namespace {

struct LargestMetricsOptions {
  std::vector<std::string> largest = {};
};

const ParamBinding<LargestMetricsOptions>& largest_metrics_params() {
  static const auto b = ParamBinding<LargestMetricsOptions>().add("largest", &LargestMetricsOptions::largest, "'new_name=a,b,...' entries");
  return b;
}

}  // namespace

// A worst case over several measurements of one thing (a gain's error on
// the reference and after transfer): what a requirement is checked against.
class LargestMetricsNode final : public Node {
  static constexpr In<Metrics> kMetrics{"metrics"};
  static constexpr Out<Metrics> kMetricsOut{"metrics"};

 public:
  static NodeSpec describe() {
    return largest_metrics_params().declare(
        NodeSpec("metrics.largest", "1",
                 "New metrics, each the largest of several named ones: 'new_name=a,b,c' entries (e.g. "
                 "region_gain_error=reference_gain_error,transferred_gain_error); a name that is not there is an "
                 "error listing those that are.")
            .input(kMetrics, "the metrics")
            .output(kMetricsOut, "one metric per entry"));
  }
  void infer(const Params& p, const FactsByPort&, FactsByPort&) const override {
    const LargestMetricsOptions o = largest_metrics_params().read(p);
    for (const std::string& entry : o.largest)
      if (entry.find('=') == std::string::npos || entry.find('=') == 0 || entry.back() == '=')
        throw std::invalid_argument(fmt::format("param 'largest': '{}' is not new_name=a,b,...", entry));
  }
  void compute(ComputeContext& ctx) const override {
    const LargestMetricsOptions o = largest_metrics_params().read(ctx.params());
    auto in = ctx.in(kMetrics);
    auto out = std::make_shared<Metrics>();
    for (const std::string& entry : o.largest) {
      const auto eq = entry.find('=');
      double best = -std::numeric_limits<double>::infinity();
      size_t from = eq + 1;
      while (from <= entry.size()) {
        const size_t comma = std::min(entry.find(',', from), entry.size());
        const std::string name = entry.substr(from, comma - from);
        best = std::max(best, named_metric(*in, name, "largest"));
        from = comma + 1;
      }
      out->set(entry.substr(0, eq), best);
    }
    ctx.out(kMetricsOut, std::move(out));
  }
};
FURROW_NODE(LargestMetricsNode);

namespace {

struct AurocOptions {
  std::string score = "novelty_score";
  double threshold = 1;
};

const ParamBinding<AurocOptions>& auroc_params() {
  static const auto b = ParamBinding<AurocOptions>()
                            .add("score", &AurocOptions::score, "the metric compared")
                            .add("threshold", &AurocOptions::threshold, "the decision threshold for the shares above it");
  return b;
}

}  // namespace

// metrics.auroc: how well one metric of each frame tells two sets apart.
class AurocNode final : public Node {
  static constexpr In<Seq<Metrics>> kNegatives{"negatives"};
  static constexpr In<Seq<Metrics>> kPositives{"positives"};
  static constexpr Out<Metrics> kMetrics{"metrics"};

 public:
  static NodeSpec describe() {
    return auroc_params().declare(
        NodeSpec("metrics.auroc", "1",
                 "How well a per-frame score tells positives (e.g. inputs outside what a model learned) from "
                 "negatives (a test split): the area under the ROC curve (1: every positive above every negative; "
                 "0.5: chance; ties count a half), and the share of each set above a threshold.")
            .input(kNegatives, "frames that should score low")
            .input(kPositives, "frames that should score high")
            .output(kMetrics,
                    "auroc, negatives_above (share of negatives above the threshold), positives_above, "
                    "negatives, positives"));
  }
  void compute(ComputeContext& ctx) const override {
    const AurocOptions o = auroc_params().read(ctx.params());
    const std::string name = o.score;
    auto read = [&](const char* port) {
      auto seq = ctx.in<Sequence>(port);
      std::vector<double> v;
      for (size_t i = 0; i < seq->size(); ++i) {
        const auto frame = seq->item<Metrics>(i);  // held: a frame from the cache lives as long as this pointer
        const double* x = frame->find(name);
        if (!x) throw std::runtime_error(fmt::format("input '{}' frame {} has no metric '{}'", port, i, name));
        v.push_back(*x);
      }
      if (v.empty()) throw std::runtime_error(fmt::format("input '{}' is empty", port));
      return v;
    };
    const std::vector<double> neg = read("negatives"), pos = read("positives");
    double wins = 0;
    for (double p : pos)
      for (double q : neg) wins += p > q ? 1 : p == q ? 0.5 : 0;
    const double t = o.threshold;
    auto above = [&](const std::vector<double>& v) {
      return double(std::count_if(v.begin(), v.end(), [&](double x) { return x > t; })) / double(v.size());
    };
    auto m = std::make_shared<Metrics>();
    m->set("auroc", wins / (double(pos.size()) * double(neg.size())));
    m->set("negatives_above", above(neg));
    m->set("positives_above", above(pos));
    m->set("negatives", double(neg.size()));
    m->set("positives", double(pos.size()));
    ctx.out(kMetrics, std::move(m));
  }
};
FURROW_NODE(AurocNode);

}  // namespace furrow
