#pragma once
// Minimal NumPy .npy (format 1.0) writer and reader for float32/float64
// arrays: the exchange format for maps and matrices (numpy.load reads it).
#include <filesystem>
#include <string>
#include <vector>

namespace furrow {

void write_npy(const std::filesystem::path& path, const std::vector<size_t>& shape, const float* data);
void write_npy(const std::filesystem::path& path, const std::vector<size_t>& shape, const double* data);

struct NpyArray {
  std::vector<size_t> shape;
  std::vector<double> data;  // converted to double, C order
};
// Reads little-endian f4/f8 arrays in C order; throws naming the file otherwise.
NpyArray read_npy(const std::filesystem::path& path);

}  // namespace furrow
