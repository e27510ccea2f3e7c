// Matrix utilities: one row of a matrix as a vector (e.g. one subject of
// face.subjects as the identity of face.instance).
#include <fmt/format.h>

#include "graph/api/param_binding.h"
#include "graph/api/registry.h"
#include "graph/api/types/matrix.h"

namespace furrow {

namespace {

struct MatrixRowOptions {
  int64_t row = 0;
};

const ParamBinding<MatrixRowOptions>& matrix_row_params() {
  static const auto b =
      ParamBinding<MatrixRowOptions>().add("row", &MatrixRowOptions::row, "which row (negative counts from the end)", -1e9, 1e9);
  return b;
}

}  // namespace

class MatrixRowNode final : public Node {
  static constexpr In<Matrix> kMatrix{"matrix"};
  static constexpr Out<Vector> kVector{"vector"};

 public:
  static NodeSpec describe() {
    return matrix_row_params().declare(
        NodeSpec("matrix.row", "1",
                 "One row of a matrix as a vector: e.g. one subject of face.subjects (a row of identity weights) "
                 "as the identity input of face.instance or face.wrinkles.")
            .input(kMatrix, "the matrix")
            .output(kVector, "the row"));
  }
  void compute(ComputeContext& ctx) const override {
    const MatrixRowOptions o = matrix_row_params().read(ctx.params());
    const Eigen::MatrixXd& m = ctx.in(kMatrix)->value;
    const long long asked = o.row;
    const long long r = asked < 0 ? asked + m.rows() : asked;
    if (r < 0 || r >= m.rows())
      throw std::runtime_error(fmt::format("row {} of a matrix with {} rows", asked, m.rows()));
    ctx.out(kVector, std::make_shared<Vector>(m.row(Eigen::Index(r)).transpose()));
  }
};
FURROW_NODE(MatrixRowNode);

}  // namespace furrow
