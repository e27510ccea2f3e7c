#include "graph/api/types/basic.h"

#include <fmt/format.h>

#include "graph/api/registry.h"

namespace furrow {

namespace {
std::vector<std::filesystem::path> write_text(const std::filesystem::path& p, const std::string& text) {
  auto file = with_default_extension(p, ".txt");
  write_file_atomic(file, text + "\n");
  return {file};
}
}  // namespace

std::vector<std::filesystem::path> Scalar::export_to(const std::filesystem::path& p) const {
  return write_text(p, fmt::format("{:.17g}", value));
}
std::string Scalar::summary() const { return fmt::format("scalar {:.6g}", value); }
std::vector<std::filesystem::path> Int::export_to(const std::filesystem::path& p) const {
  return write_text(p, std::to_string(value));
}
std::vector<std::filesystem::path> String::export_to(const std::filesystem::path& p) const {
  return write_text(p, value);
}
std::vector<std::filesystem::path> Path::export_to(const std::filesystem::path& p) const {
  return write_text(p, value.string());
}

void Path::hash(Hasher& h) const {
  h.add(value.string());
  std::error_code ec;
  if (std::filesystem::is_regular_file(value, ec)) h.add_file_content(value);
}

static ValueTypeInfo scalar_info() {
  return {Scalar::kType, 1, "a double-precision number", [](BinaryReader& r, uint32_t) -> ValuePtr {
            return std::make_shared<Scalar>(r.f64());
          }};
}
static ValueTypeInfo int_info() {
  return {Int::kType, 1, "a 64-bit integer", [](BinaryReader& r, uint32_t) -> ValuePtr {
            return std::make_shared<Int>(r.i64());
          }};
}
static ValueTypeInfo string_info() {
  return {String::kType, 1, "a text string", [](BinaryReader& r, uint32_t) -> ValuePtr {
            return std::make_shared<String>(r.str());
          }};
}
static ValueTypeInfo path_info() {
  return {Path::kType, 1, "a file or folder path (hashed with the file's content)", [](BinaryReader& r, uint32_t) -> ValuePtr {
            return std::make_shared<Path>(r.str());
          }};
}
FURROW_VALUE_TYPE(scalar_info);
FURROW_VALUE_TYPE(int_info);
FURROW_VALUE_TYPE(string_info);
FURROW_VALUE_TYPE(path_info);

}  // namespace furrow
