#include "graph/api/types/sequence.h"

#include <fmt/format.h>

#include "graph/api/registry.h"

namespace furrow {

Sequence::Sequence(std::string elem, std::vector<ValuePtr> values, std::vector<double> t)
    : elem_type(std::move(elem)), times(std::move(t)) {
  items_.reserve(values.size());
  for (auto& v : values) items_.push_back(Item{std::move(v), {}, nullptr});
}

std::shared_ptr<Sequence> Sequence::referencing(std::string elem, const std::vector<Key>& keys,
                                                std::shared_ptr<const FrameStore> store, std::vector<double> t) {
  auto s = std::make_shared<Sequence>();
  s->elem_type = std::move(elem);
  s->times = std::move(t);
  s->items_.reserve(keys.size());
  for (const auto& k : keys) s->items_.push_back(Item{nullptr, k, store});
  return s;
}

ValuePtr Sequence::at(size_t i) const {
  const Item& it = items_.at(i);
  return it.store ? it.store->load_frame(it.key) : it.value;
}

void Sequence::push_back(ValuePtr v) { items_.push_back(Item{std::move(v), {}, nullptr}); }

void Sequence::push_from(const Sequence& other, size_t i) { items_.push_back(other.items_.at(i)); }

bool Sequence::references_only(const std::filesystem::path& root) const {
  for (const auto& it : items_)
    if (!it.store || it.store->root() != root) return false;
  return true;
}

std::vector<Key> Sequence::frame_keys() const {
  std::vector<Key> keys;
  keys.reserve(items_.size());
  for (const auto& it : items_) keys.push_back(it.key);
  return keys;
}

// The content, whether frames are held or referenced: a referenced frame is
// loaded, hashed and let go.
void Sequence::hash(Hasher& h) const {
  h.add(elem_type).add(uint64_t(items_.size()));
  for (size_t i = 0; i < items_.size(); ++i) h.add(at(i)->content_key());
  h.add(uint64_t(times.size()));
  for (double t : times) h.add(t);
}

void Sequence::serialize(BinaryWriter& w) const {
  w.str(elem_type);
  w.u64(items_.size());
  auto& reg = Registry::global();
  for (size_t i = 0; i < items_.size(); ++i) {
    const ValuePtr v = at(i);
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
  for (const auto& it : items_) n += it.value ? it.value->byte_size() + sizeof(Item) : sizeof(Item);
  return n;
}

std::vector<std::filesystem::path> Sequence::export_to(const std::filesystem::path& p) const {
  // `file: meshes.ply` names the frames' format: the folder is `meshes/`
  // and each frame `meshes/000000.ply` (without an extension, each frame
  // takes its type's default).
  const std::string ext = p.extension().string();
  const std::filesystem::path folder = ext.empty() ? p : std::filesystem::path(p).replace_extension();
  std::vector<std::filesystem::path> files;
  std::filesystem::create_directories(folder);
  for (size_t i = 0; i < items_.size(); ++i) {
    auto got = at(i)->export_to(folder / (fmt::format("{:06d}", i) + ext));
    files.insert(files.end(), got.begin(), got.end());
  }
  return files;
}

std::string Sequence::summary() const { return fmt::format("seq<{}> of {} frames", elem_type, items_.size()); }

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
    s->push_back(reg.deserialize(type, version, item));
  }
  s->times = r.pod_vector<double>();
  if (!s->times.empty() && s->times.size() != s->size()) throw CorruptData("sequence times disagree");
  return s;
}

static ValueTypeInfo seq_info() { return {"seq", 1, "an ordered frame sequence seq<T> of any value type", read_sequence}; }
FURROW_VALUE_TYPE(seq_info);

}  // namespace furrow
