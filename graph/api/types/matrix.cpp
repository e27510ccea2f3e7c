#include "graph/api/types/matrix.h"

#include <fmt/format.h>

#include "base/io/npy.h"
#include "graph/api/registry.h"

namespace furrow {

namespace {
void hash_doubles(Hasher& h, const double* p, size_t n) {
  for (size_t i = 0; i < n; ++i) h.add(p[i]);  // canonicalises -0.0 / NaN
}

std::vector<std::filesystem::path> export_matrix(const std::filesystem::path& p, const Eigen::MatrixXd& m,
                                                 bool is_vector) {
  auto file = with_default_extension(p, ".npy");
  if (file.extension() == ".csv") {
    std::string text;
    for (Eigen::Index r = 0; r < m.rows(); ++r) {
      for (Eigen::Index c = 0; c < m.cols(); ++c) text += fmt::format("{}{:.17g}", c ? "," : "", m(r, c));
      text += "\n";
    }
    write_file_atomic(file, text);
  } else {
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm = m;
    std::vector<size_t> shape = is_vector ? std::vector<size_t>{size_t(m.rows())}
                                          : std::vector<size_t>{size_t(m.rows()), size_t(m.cols())};
    write_npy(file, shape, rm.data());
  }
  return {file};
}
}  // namespace

void Matrix::hash(Hasher& h) const {
  h.add(int64_t(value.rows())).add(int64_t(value.cols()));
  hash_doubles(h, value.data(), size_t(value.size()));
}
void Matrix::serialize(BinaryWriter& w) const {
  w.i64(value.rows());
  w.i64(value.cols());
  w.pod_array(value.data(), size_t(value.size()));
}
std::vector<std::filesystem::path> Matrix::export_to(const std::filesystem::path& p) const {
  return export_matrix(p, value, false);
}
std::string Matrix::summary() const { return fmt::format("matrix {}x{}", value.rows(), value.cols()); }

void Vector::hash(Hasher& h) const {
  h.add(int64_t(value.size()));
  hash_doubles(h, value.data(), size_t(value.size()));
}
void Vector::serialize(BinaryWriter& w) const { w.pod_array(value.data(), size_t(value.size())); }
std::vector<std::filesystem::path> Vector::export_to(const std::filesystem::path& p) const {
  return export_matrix(p, value, true);
}
std::string Vector::summary() const { return fmt::format("vector[{}]", value.size()); }

static ValueTypeInfo matrix_info() {
  return {Matrix::kType, 1, "a dense double matrix (Eigen::MatrixXd)", [](BinaryReader& r, uint32_t) -> ValuePtr {
            int64_t rows = r.i64(), cols = r.i64();
            if (rows < 0 || cols < 0) throw CorruptData("negative matrix size");
            auto m = std::make_shared<Matrix>(Eigen::MatrixXd(rows, cols));
            r.pod_array(m->value.data(), size_t(rows * cols));
            return m;
          }};
}
static ValueTypeInfo vector_info() {
  return {Vector::kType, 1, "a dense double vector (Eigen::VectorXd)", [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto v = r.pod_vector<double>();
            return std::make_shared<Vector>(Eigen::Map<Eigen::VectorXd>(v.data(), Eigen::Index(v.size())));
          }};
}
FURROW_VALUE_TYPE(matrix_info);
FURROW_VALUE_TYPE(vector_info);

void write_eigen(BinaryWriter& w, const Eigen::MatrixXd& m) {
  w.i64(m.rows());
  w.i64(m.cols());
  w.pod_array(m.data(), size_t(m.size()));
}

Eigen::MatrixXd read_eigen(BinaryReader& r) {
  const int64_t rows = r.i64(), cols = r.i64();
  if (rows < 0 || cols < 0 || (rows && uint64_t(cols) > r.remaining() / 8 / uint64_t(rows)))
    throw CorruptData("matrix shape past end of data");
  Eigen::MatrixXd m(rows, cols);
  r.pod_array(m.data(), size_t(m.size()));
  return m;
}

}  // namespace furrow
