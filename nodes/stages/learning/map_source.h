#pragma once
// Maps read on demand, one at a time: what training walks through, so that it
// holds a batch and a small buffer rather than the data set (a seq<float_map>
// whose frames stay in the cache, see SequenceMapSource; or a MapSet already
// in memory). Plain C++ (no libtorch).
//
//   MapSetSource source(maps);                     // or SequenceMapSource
//   MapSet batch = read_maps(source, {4, 0, 9});   // three maps, masks filled
#include <cstddef>
#include <cstdint>
#include <vector>

#include "nodes/stages/learning/map_set.h"

namespace furrow {

class MapSource {
 public:
  virtual ~MapSource() = default;
  virtual size_t count() const = 0;
  virtual int size() const = 0;  // every map is size × size
  // Map i: size² values (displacement units) into `values` and its validity
  // (nonzero = valid; all ones for a map without a mask) into `mask`. Safe to
  // call from several threads at once.
  virtual void read(size_t i, float* values, uint8_t* mask) const = 0;
};

// A MapSet as a source (it must outlive the source).
class MapSetSource final : public MapSource {
 public:
  explicit MapSetSource(const MapSet& set) : set_(set) {}
  size_t count() const override { return set_.count(); }
  int size() const override { return set_.size; }
  void read(size_t i, float* values, uint8_t* mask) const override;

 private:
  const MapSet& set_;
};

// The maps `indices` of `source`, in that order, as one MapSet (masks filled).
MapSet read_maps(const MapSource& source, const std::vector<size_t>& indices);
// Maps first .. first + count − 1.
MapSet read_maps(const MapSource& source, size_t first, size_t count);
// At most `max_count` indices of 0 .. n−1, evenly strided from 0 (all of them
// when n ≤ max_count); principal_components samples its rows so too.
std::vector<size_t> strided_indices(size_t n, size_t max_count);

}  // namespace furrow
