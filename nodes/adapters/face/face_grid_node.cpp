// face.grid: every subject × every expression (and age) as zipped
// sequences, so one foreach over face.wrinkles or face.instance makes a
// figure's grid (the paper's Fig. 10: N identities × M expressions).
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/basic.h"
#include "graph/api/types/matrix.h"
#include "graph/api/types/sequence.h"

namespace furrow {

namespace {

struct FaceGridOptions {
  std::vector<double> ages = {35};
  int64_t subjects = 0;
};

const ParamBinding<FaceGridOptions>& face_grid_params() {
  static const auto b = ParamBinding<FaceGridOptions>()
                            .add("ages", &FaceGridOptions::ages, "the ages (years); one: every cell that age")
                            .add("subjects", &FaceGridOptions::subjects, "use only the first this many rows (0: all)", 0, 1e6);
  return b;
}

}  // namespace

class FaceGridNode final : public Node {
  static constexpr In<Matrix> kIdentities{"identities"};
  static constexpr In<Seq<Vector>> kExpressions{"expressions"};
  static constexpr Out<Seq<Vector>> kIdentitiesOut{"identities"};
  static constexpr Out<Seq<Vector>> kExpressionsOut{"expressions"};
  static constexpr Out<Seq<Scalar>> kAges{"ages"};

 public:
  static NodeSpec describe() {
    return face_grid_params().declare(
        NodeSpec("face.grid", "1",
                 "Every row of identities (subjects) × every expression × every age, row-major (subject, then "
                 "expression, then age), as three zipped sequences of equal length: feed them to face.wrinkles or "
                 "face.instance with foreach: [identity, expression, age].")
            .input(kIdentities, "one row of identity weights per subject")
            .input(kExpressions, "expression weight vectors (face.expression_set)")
            .output(kIdentitiesOut, "the subject of each cell")
            .output(kExpressionsOut, "the expression of each cell")
            .output(kAges, "the age of each cell"));
  }
  void compute(ComputeContext& ctx) const override {
    const FaceGridOptions o = face_grid_params().read(ctx.params());
    const Eigen::MatrixXd& ids = ctx.in(kIdentities)->value;
    auto exprs = ctx.in(kExpressions);
    const auto ages = o.ages;
    if (ages.empty()) throw std::runtime_error("param 'ages' is empty");
    const long long asked = o.subjects;
    if (asked > ids.rows())
      throw std::runtime_error(fmt::format("param 'subjects' asks for {} subjects, input 'identities' has {}", asked, ids.rows()));
    const Eigen::Index n = asked > 0 ? Eigen::Index(asked) : ids.rows();
    std::vector<ValuePtr> id_items, exp_items, age_items;
    for (Eigen::Index s = 0; s < n; ++s)
      for (size_t e = 0; e < exprs->size(); ++e)
        for (double a : ages) {
          id_items.push_back(std::make_shared<Vector>(ids.row(s).transpose()));
          exp_items.push_back(exprs->at(e));
          age_items.push_back(std::make_shared<Scalar>(a));
        }
    ctx.out(kIdentitiesOut, std::make_shared<Sequence>("vector", std::move(id_items)));
    ctx.out(kExpressionsOut, std::make_shared<Sequence>("vector", std::move(exp_items)));
    ctx.out(kAges, std::make_shared<Sequence>("scalar", std::move(age_items)));
  }
};
FURROW_NODE(FaceGridNode);

}  // namespace furrow
