#pragma once
// Values that flow between nodes. A value is immutable once made and moves as
// shared_ptr<const Value>: never copied, never mutated. Each value type says
// how to hash its content, how to (de)serialize itself for the cache in a
// versioned binary form, how big it is, and how to export itself to a
// user-facing file.
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "base/io/atomic_file.h"  // write_file_atomic, what every export_to uses
#include "graph/api/binary_io.h"
#include "graph/api/hash.h"

namespace furrow {

class Value;
using ValuePtr = std::shared_ptr<const Value>;

class Value {
 public:
  virtual ~Value() = default;
  // Registered type name, e.g. "float_map" or "seq<mesh>".
  virtual std::string type_name() const = 0;
  virtual void hash(Hasher& h) const = 0;
  virtual void serialize(BinaryWriter& w) const = 0;
  virtual size_t byte_size() const = 0;
  // Writes the value to `path`. If `path` has no extension the type picks its
  // default one. Returns the files written (a type may write several).
  virtual std::vector<std::filesystem::path> export_to(const std::filesystem::path& path) const = 0;
  // One-line human summary for logs and `furrow cache ls`.
  virtual std::string summary() const { return type_name(); }
  // Files or folders outside the value that it stands for (a path value
  // naming a folder a node wrote). The disk cache treats a cached value whose
  // data is gone as a miss, so the node runs again instead of handing on a
  // dangling reference.
  virtual std::vector<std::filesystem::path> referenced_data() const { return {}; }

  Key content_key() const {
    Hasher h;
    h.add(type_name());
    hash(h);
    return h.digest();
  }
};

// Reads a payload written by Value::serialize. `version` is the type version
// that wrote it, so readers can keep old cache entries readable or reject them.
using Deserializer = std::function<ValuePtr(BinaryReader&, uint32_t version)>;

struct ValueTypeInfo {
  std::string name;
  uint32_t version = 1;
  std::string doc;
  Deserializer deserialize;
};

// Appends `suffix` as the extension when `path` has none.
std::filesystem::path with_default_extension(const std::filesystem::path& path, const std::string& ext);


template <class T>
std::shared_ptr<const T> value_cast(const ValuePtr& v) {
  return std::dynamic_pointer_cast<const T>(v);
}

}  // namespace furrow
