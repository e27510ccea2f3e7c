#pragma once
// Dense Eigen matrices and vectors as values (double precision).
#include <Eigen/Dense>

#include "graph/api/value.h"

namespace furrow {

struct Matrix final : Value {
  Eigen::MatrixXd value;
  Matrix() = default;
  explicit Matrix(Eigen::MatrixXd m) : value(std::move(m)) {}
  static constexpr const char* kType = "matrix";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override { return sizeof(*this) + sizeof(double) * size_t(value.size()); }
  // .npy (default) or .csv
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

struct Vector final : Value {
  Eigen::VectorXd value;
  Vector() = default;
  explicit Vector(Eigen::VectorXd v) : value(std::move(v)) {}
  static constexpr const char* kType = "vector";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override { return sizeof(*this) + sizeof(double) * size_t(value.size()); }
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

// Raw (de)serialization of a dense matrix: rows, cols, column-major doubles.
// For value types that embed matrices.
void write_eigen(BinaryWriter& w, const Eigen::MatrixXd& m);
Eigen::MatrixXd read_eigen(BinaryReader& r);

}  // namespace furrow
