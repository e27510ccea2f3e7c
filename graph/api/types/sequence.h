#pragma once
// An ordered frame sequence of values of one type, with optional frame times.
//
// A frame is either a value held here or a reference to an entry of the disk
// cache (a foreach output read back, or a split or slice of one): `at(i)`
// loads a referenced frame when asked and does not keep it, so a consumer
// that walks the frames holds one at a time, not the sequence. Splitting or
// slicing copies references, not frames; the engine stores an all-reference
// sequence as a list of keys.
#include <filesystem>
#include <optional>
#include <vector>

#include "graph/api/value.h"

namespace furrow {

// Where referenced frames live (the disk cache): loads one entry by key.
class FrameStore {
 public:
  virtual ~FrameStore() = default;
  // Throws, naming the key and the store, when the entry is gone or corrupt.
  virtual ValuePtr load_frame(const Key& key) const = 0;
  virtual const std::filesystem::path& root() const = 0;
};

struct Sequence final : Value {
  std::string elem_type;
  std::vector<double> times;  // empty, or one time (seconds) per item

  Sequence() = default;
  Sequence(std::string elem, std::vector<ValuePtr> values, std::vector<double> t = {});
  // Frames that stay in `store` until asked for.
  static std::shared_ptr<Sequence> referencing(std::string elem, const std::vector<Key>& keys,
                                               std::shared_ptr<const FrameStore> store, std::vector<double> t = {});

  size_t size() const { return items_.size(); }
  // Frame i's time, where the sequence has times (what append_frame takes).
  std::optional<double> time_of(size_t i) const { return times.empty() ? std::nullopt : std::optional<double>(times.at(i)); }
  // Frame i, loaded from the store when it is a reference.
  ValuePtr at(size_t i) const;
  template <class T>
  std::shared_ptr<const T> item(size_t i) const { return value_cast<T>(at(i)); }

  void push_back(ValuePtr v);
  // Appends other's frame i as it is there: a reference stays a reference.
  void push_from(const Sequence& other, size_t i);
  // Whether every frame is a reference into the store rooted at `root`
  // (then frame_keys() says the whole sequence).
  bool references_only(const std::filesystem::path& root) const;
  std::vector<Key> frame_keys() const;

  std::string type_name() const override { return "seq<" + elem_type + ">"; }
  void hash(Hasher& h) const override;
  void serialize(BinaryWriter& w) const override;
  // What the sequence holds in memory: referenced frames count as their key.
  size_t byte_size() const override;
  // Writes a folder NAME/ with one file per frame, NAME/000000.ext ...
  std::vector<std::filesystem::path> export_to(const std::filesystem::path& p) const override;
  std::string summary() const override;

 private:
  struct Item {
    ValuePtr value;                            // held here, or
    Key key;                                   // the entry it is in
    std::shared_ptr<const FrameStore> store;   // ... and where (null when held)
  };
  std::vector<Item> items_;
};

}  // namespace furrow
