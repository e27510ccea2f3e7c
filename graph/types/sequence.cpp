#include "graph/types/sequence.h"

#include <fmt/format.h>

#include "graph/registry.h"

namespace furrow {

void Sequence::hash(Hasher& h) const {
  h.add(elem_type).add(uint64_t(items.size()));
  for (auto& v : items) h.add(v->content_key());
  h.add(uint64_t(times.size()));
  for (double t : times) h.add(t);
}

void Sequence::serialize(BinaryWriter& w) const {
  w.str(elem_type);
  w.u64(items.size());
  auto& reg = Registry::global();
  for (auto& v : items) {
    BinaryWriter item;
    v->serialize(item);
    w.str(v->type_name());
    w.u32(reg.value_type_version(v->type_name()));
    w.str(item.data());
  }
  w.pod_vector(times);
}

size_t Sequence::byte_size() const {
  size_t n = sizeof(*this) + times.size() * sizeof(double);
  for (auto& v : items) n += v->byte_size();
  return n;
}

std::vector<std::filesystem::path> Sequence::export_to(const std::filesystem::path& p) const {
  std::vector<std::filesystem::path> files;
  std::filesystem::create_directories(p);
  for (size_t i = 0; i < items.size(); ++i) {
    auto got = items[i]->export_to(p / fmt::format("{:06d}", i));
    files.insert(files.end(), got.begin(), got.end());
  }
  return files;
}

std::string Sequence::summary() const { return fmt::format("seq<{}> of {} frames", elem_type, items.size()); }

static ValuePtr read_sequence(BinaryReader& r, uint32_t) {
  auto s = std::make_shared<Sequence>();
  s->elem_type = r.str();
  uint64_t n = r.u64();
  auto& reg = Registry::global();
  for (uint64_t i = 0; i < n; ++i) {
    std::string type = r.str();
    uint32_t version = r.u32();
    std::string payload = r.str();
    BinaryReader item(payload);
    s->items.push_back(reg.deserialize(type, version, item));
  }
  s->times = r.pod_vector<double>();
  if (!s->times.empty() && s->times.size() != s->items.size()) throw CorruptData("sequence times disagree");
  return s;
}

static ValueTypeInfo seq_info() { return {"seq", 1, "an ordered frame sequence seq<T> of any value type", read_sequence}; }
FURROW_VALUE_TYPE(seq_info);

}  // namespace furrow
