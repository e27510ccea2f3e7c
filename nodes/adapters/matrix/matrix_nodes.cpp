// Matrix utilities: one row of a matrix as a vector (e.g. one subject of
// face.subjects as the identity of face.instance).
#include <fmt/format.h>

#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"

namespace furrow {

class MatrixRowNode final : public Node {
  static constexpr In<Matrix> kMatrix{"matrix"};
  static constexpr Out<Vector> kVector{"vector"};

 public:
  static NodeSpec describe() {
    return NodeSpec("matrix.row", "1",
                    "One row of a matrix as a vector: e.g. one subject of face.subjects (a row of identity weights) "
                    "as the identity input of face.instance or face.wrinkles.")
        .input(kMatrix, "the matrix")
        .output(kVector, "the row")
        .param_int("row", 0, "which row (negative counts from the end)", -1e9, 1e9);
  }
  void compute(ComputeContext& ctx) const override {
    const Eigen::MatrixXd& m = ctx.in(kMatrix)->value;
    const long long asked = ctx.params().get_int("row");
    const long long r = asked < 0 ? asked + m.rows() : asked;
    if (r < 0 || r >= m.rows())
      throw std::runtime_error(fmt::format("row {} of a matrix with {} rows", asked, m.rows()));
    ctx.out(kVector, std::make_shared<Vector>(m.row(Eigen::Index(r)).transpose()));
  }
};
FURROW_NODE(MatrixRowNode);

}  // namespace furrow
