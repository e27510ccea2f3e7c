#include "graph/api/picture_makers.h"

#include <fmt/format.h>

#include <map>
#include <mutex>
#include <stdexcept>

namespace furrow {
namespace {

struct Makers {
  std::mutex mu;
  std::map<std::pair<std::string, bool>, PictureMaker> by_type;  // (value type, whole sequence) -> maker
};
Makers& makers() {
  static Makers m;
  return m;
}

}  // namespace

void add_picture_maker(PictureMaker m) {
  Makers& all = makers();
  std::lock_guard<std::mutex> lk(all.mu);
  const auto key = std::pair{m.value_type, m.whole_sequence};
  if (const auto it = all.by_type.find(key); it != all.by_type.end())
    throw std::runtime_error(fmt::format("a picture maker for {} is registered twice ({} and {})",
                                         m.whole_sequence ? seq_type(m.value_type) : m.value_type, it->second.node_type, m.node_type));
  all.by_type.emplace(key, std::move(m));
}

const PictureMaker* find_picture_maker(const std::string& value_type, bool whole_sequence) {
  Makers& all = makers();
  std::lock_guard<std::mutex> lk(all.mu);
  const auto it = all.by_type.find({value_type, whole_sequence});
  return it == all.by_type.end() ? nullptr : &it->second;  // map nodes stay put
}

}  // namespace furrow
