#include "nodes/stages/learning/map_source.h"

#include <algorithm>
#include <stdexcept>

namespace furrow {

void MapSetSource::read(size_t i, float* values, uint8_t* mask) const {
  if (i >= set_.count()) throw std::out_of_range("map index outside the set");
  const size_t t = set_.texels();
  std::copy_n(set_.values.data() + i * t, t, values);
  if (set_.masks.empty()) std::fill_n(mask, t, uint8_t(1));
  else std::copy_n(set_.masks.data() + i * t, t, mask);
}

MapSet read_maps(const MapSource& source, const std::vector<size_t>& indices) {
  MapSet s;
  s.size = source.size();
  const size_t t = s.texels();
  s.values.resize(indices.size() * t);
  s.masks.resize(indices.size() * t);
  for (size_t k = 0; k < indices.size(); ++k) source.read(indices[k], s.values.data() + k * t, s.masks.data() + k * t);
  return s;
}

MapSet read_maps(const MapSource& source, size_t first, size_t count) {
  std::vector<size_t> indices(count);
  for (size_t k = 0; k < count; ++k) indices[k] = first + k;
  return read_maps(source, indices);
}

std::vector<size_t> strided_indices(size_t n, size_t max_count) {
  if (max_count == 0) return {};
  const size_t stride = std::max<size_t>(1, (n + max_count - 1) / max_count);
  std::vector<size_t> idx;
  for (size_t i = 0; i < n; i += stride) idx.push_back(i);
  return idx;
}

}  // namespace furrow
