#pragma once
// An ordered frame sequence of values of one type, with optional frame times.
#include <vector>

#include "graph/value.h"

namespace furrow {

struct Sequence final : Value {
  std::string elem_type;
  std::vector<ValuePtr> items;
  std::vector<double> times;  // empty, or one time (seconds) per item

  Sequence() = default;
  Sequence(std::string elem, std::vector<ValuePtr> it, std::vector<double> t = {})
      : elem_type(std::move(elem)), items(std::move(it)), times(std::move(t)) {}

  size_t size() const { return items.size(); }
  const ValuePtr& at(size_t i) const { return items.at(i); }
  template <class T>
  std::shared_ptr<const T> item(size_t i) const { return value_cast<T>(items.at(i)); }

  std::string type_name() const override { return "seq<" + elem_type + ">"; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  size_t byte_size() const override;
  // Writes a folder NAME/ with one file per frame, NAME/000000.ext ...
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;
};

}  // namespace furrow
