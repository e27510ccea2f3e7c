#pragma once
// Named numbers (metrics) and general tables.
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "graph/api/value.h"

namespace furrow {

// Ordered named numbers; every exported metrics output is merged into the
// run folder's metrics.json.
struct Metrics final : Value {
  std::vector<std::pair<std::string, double>> values;

  void set(const std::string& name, double v);
  const double* find(const std::string& name) const;

  static constexpr const char* kType = "metrics";  // the name registered, declared and shown

  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override;
  // .json (default) or .csv
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

using Cell = std::variant<double, std::string>;

// A table of rows × named columns whose cells are numbers or text.
struct Table final : Value {
  std::vector<std::string> columns;
  std::vector<std::vector<Cell>> rows;

  static constexpr const char* kType = "table";  // the name registered, declared and shown

  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override;
  // No extension: NAME.csv and NAME.md; or one of .csv, .md, .json.
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
  std::string to_csv() const;
  std::string to_markdown() const;
};

}  // namespace furrow
