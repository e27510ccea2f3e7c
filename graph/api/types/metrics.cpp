#include "graph/api/types/metrics.h"

#include <fmt/format.h>

#include <nlohmann/json.hpp>

#include "graph/api/registry.h"

namespace furrow {

namespace {
std::string cell_text(const Cell& c) {
  if (auto* d = std::get_if<double>(&c)) return fmt::format("{:.6g}", *d);
  return std::get<std::string>(c);
}
std::string csv_escape(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}
}  // namespace

void Metrics::set(const std::string& name, double v) {
  for (auto& [n, x] : values)
    if (n == name) { x = v; return; }
  values.emplace_back(name, v);
}

const double* Metrics::find(const std::string& name) const {
  for (auto& [n, x] : values)
    if (n == name) return &x;
  return nullptr;
}

void Metrics::hash(Hasher& h) const {
  h.add(uint64_t(values.size()));
  for (auto& [n, v] : values) h.add(n).add(v);
}

void Metrics::serialize(BinaryWriter& w) const {
  w.u64(values.size());
  for (auto& [n, v] : values) { w.str(n); w.f64(v); }
}

size_t Metrics::byte_size() const {
  size_t n = sizeof(*this);
  for (auto& [k, _] : values) n += k.size() + 40;
  return n;
}

std::vector<std::filesystem::path> Metrics::export_to(const std::filesystem::path& p) const {
  auto file = with_default_extension(p, ".json");
  if (file.extension() == ".csv") {
    std::string text = "name,value\n";
    for (auto& [n, v] : values) text += fmt::format("{},{:.17g}\n", csv_escape(n), v);
    write_file_atomic(file, text);
  } else {
    nlohmann::ordered_json j = nlohmann::ordered_json::object();
    for (auto& [n, v] : values) j[n] = v;
    write_file_atomic(file, j.dump(2) + "\n");
  }
  return {file};
}

std::string Metrics::summary() const {
  std::string s = "metrics";
  for (size_t i = 0; i < values.size() && i < 4; ++i) s += fmt::format(" {}={:.4g}", values[i].first, values[i].second);
  if (values.size() > 4) s += " ...";
  return s;
}

void Table::hash(Hasher& h) const {
  h.add(uint64_t(columns.size()));
  for (auto& c : columns) h.add(c);
  h.add(uint64_t(rows.size()));
  for (auto& r : rows) {
    h.add(uint64_t(r.size()));
    for (auto& c : r) {
      h.add(uint64_t(c.index()));
      std::visit([&](const auto& x) { h.add(x); }, c);
    }
  }
}

void Table::serialize(BinaryWriter& w) const {
  w.u64(columns.size());
  for (auto& c : columns) w.str(c);
  w.u64(rows.size());
  for (auto& r : rows) {
    w.u64(r.size());
    for (auto& c : r) {
      w.u8(uint8_t(c.index()));
      if (auto* d = std::get_if<double>(&c)) w.f64(*d);
      else w.str(std::get<std::string>(c));
    }
  }
}

size_t Table::byte_size() const { return sizeof(*this) + rows.size() * columns.size() * 40; }

std::string Table::to_csv() const {
  std::string t;
  for (size_t i = 0; i < columns.size(); ++i) t += (i ? "," : "") + csv_escape(columns[i]);
  t += "\n";
  for (auto& r : rows) {
    for (size_t i = 0; i < r.size(); ++i) {
      std::string s = std::holds_alternative<double>(r[i]) ? fmt::format("{:.17g}", std::get<double>(r[i]))
                                                          : csv_escape(std::get<std::string>(r[i]));
      t += (i ? "," : "") + s;
    }
    t += "\n";
  }
  return t;
}

std::string Table::to_markdown() const {
  std::string t = "|";
  for (auto& c : columns) t += " " + c + " |";
  t += "\n|";
  for (size_t i = 0; i < columns.size(); ++i) t += " --- |";
  t += "\n";
  for (auto& r : rows) {
    t += "|";
    for (auto& c : r) t += " " + cell_text(c) + " |";
    t += "\n";
  }
  return t;
}

std::vector<std::filesystem::path> Table::export_to(const std::filesystem::path& p) const {
  auto ext = p.extension().string();
  std::vector<std::filesystem::path> files;
  if (ext.empty() || ext == ".csv") {
    auto f = ext.empty() ? std::filesystem::path(p.string() + ".csv") : p;
    write_file_atomic(f, to_csv());
    files.push_back(f);
  }
  if (ext.empty() || ext == ".md") {
    auto f = ext.empty() ? std::filesystem::path(p.string() + ".md") : p;
    write_file_atomic(f, to_markdown());
    files.push_back(f);
  }
  if (ext == ".json") {
    nlohmann::ordered_json j = nlohmann::ordered_json::array();
    for (auto& r : rows) {
      nlohmann::ordered_json o;
      for (size_t i = 0; i < r.size() && i < columns.size(); ++i)
        std::visit([&](const auto& x) { o[columns[i]] = x; }, r[i]);
      j.push_back(o);
    }
    write_file_atomic(p, j.dump(2) + "\n");
    files.push_back(p);
  }
  if (files.empty()) throw std::runtime_error(fmt::format("a table exports as .csv, .md or .json, not '{}'", ext));
  return files;
}

std::string Table::summary() const { return fmt::format("table {} rows x {} columns", rows.size(), columns.size()); }

static ValueTypeInfo metrics_info() {
  return {Metrics::kType, 1, "named numbers, merged into metrics.json when exported", [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto m = std::make_shared<Metrics>();
            uint64_t n = r.u64();
            for (uint64_t i = 0; i < n; ++i) {
              std::string k = r.str();
              m->values.emplace_back(k, r.f64());
            }
            return m;
          }};
}
static ValueTypeInfo table_info() {
  return {Table::kType, 1, "rows of named columns holding numbers or text (CSV, Markdown, JSON)",
          [](BinaryReader& r, uint32_t) -> ValuePtr {
            auto t = std::make_shared<Table>();
            uint64_t nc = r.u64();
            for (uint64_t i = 0; i < nc; ++i) t->columns.push_back(r.str());
            uint64_t nr = r.u64();
            for (uint64_t i = 0; i < nr; ++i) {
              std::vector<Cell> row;
              uint64_t n = r.u64();
              for (uint64_t k = 0; k < n; ++k) {
                if (r.u8() == 0) row.emplace_back(r.f64());
                else row.emplace_back(r.str());
              }
              t->rows.push_back(std::move(row));
            }
            return t;
          }};
}
FURROW_VALUE_TYPE(metrics_info);
FURROW_VALUE_TYPE(table_info);

}  // namespace furrow
