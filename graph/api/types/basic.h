#pragma once
// Scalar, integer, string and path values.
#include <filesystem>
#include <string>

#include "graph/api/value.h"

namespace furrow {

struct Scalar final : Value {
  double value = 0;
  explicit Scalar(double v = 0) : value(v) {}
  static constexpr const char* kType = "scalar";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override { h.add(value); }
  void serialize(BinaryWriter& w) const override { w.f64(value); }
  size_t byte_size() const override { return sizeof(*this); }
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

struct Int final : Value {
  int64_t value = 0;
  explicit Int(int64_t v = 0) : value(v) {}
  static constexpr const char* kType = "int";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override { h.add(value); }
  void serialize(BinaryWriter& w) const override { w.i64(value); }
  size_t byte_size() const override { return sizeof(*this); }
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override { return "int " + std::to_string(value); }
};

struct String final : Value {
  std::string value;
  explicit String(std::string v = {}) : value(std::move(v)) {}
  static constexpr const char* kType = "string";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override { h.add(value); }
  void serialize(BinaryWriter& w) const override { w.str(value); }
  size_t byte_size() const override { return sizeof(*this) + value.size(); }
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override { return "string \"" + value.substr(0, 40) + "\""; }
};

// A path to a file or folder on disk. Its hash includes the file's content
// (for a file), so a value naming a changed file has a new key.
struct Path final : Value {
  std::filesystem::path value;
  explicit Path(std::filesystem::path v = {}) : value(std::move(v)) {}
  static constexpr const char* kType = "path";  // the name registered, declared and shown
  std::string type_name() const override { return kType; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override { w.str(value.string()); }
  size_t byte_size() const override { return sizeof(*this) + value.native().size(); }
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override { return "path " + value.string(); }
  std::vector<std::filesystem::path> referenced_data() const override {
    if (value.empty()) return {};
    return {value};
  }
};

}  // namespace furrow
