// Matrix utilities: one row of a matrix as a vector (e.g. one subject of
// face.subjects as the identity of face.instance).
#include <fmt/format.h>

#include "graph/registry.h"
#include "graph/types/matrix.h"

namespace furrow {

class MatrixRowNode final : public Node {
 public:
  static NodeSpec describe() {
    return NodeSpec("matrix.row", "1",
                    "One row of a matrix as a vector: e.g. one subject of face.subjects (a row of identity weights) "
                    "as the identity input of face.instance or face.wrinkles.")
        .input("matrix", "matrix", "the matrix")
        .output("vector", "vector", "the row")
        .param_int("row", 0, "which row (negative counts from the end)", -1e9, 1e9);
  }
  void compute(ComputeContext& ctx) const override {
    const Eigen::MatrixXd& m = ctx.in<Matrix>("matrix")->value;
    const long long asked = ctx.params().get_int("row");
    const long long r = asked < 0 ? asked + m.rows() : asked;
    if (r < 0 || r >= m.rows())
      throw std::runtime_error(fmt::format("row {} of a matrix with {} rows", asked, m.rows()));
    ctx.out("vector", std::make_shared<Vector>(m.row(Eigen::Index(r)).transpose()));
  }
};
FURROW_NODE(MatrixRowNode);

}  // namespace furrow
