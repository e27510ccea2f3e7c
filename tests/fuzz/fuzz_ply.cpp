// libFuzzer target: the PLY reader (ascii, binary little and big endian) on
// any bytes, vertex scalars included.
#include <stdexcept>

#include "fuzz_input_file.h"
#include "nodes/stages/mesh_io/ply_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = furrow::fuzz::as_file(data, size, "input.ply");
  try {
    furrow::MeshReadReport report;
    furrow::VertexScalars scalars;
    (void)furrow::read_ply(file, {}, &report, &scalars);
  } catch (const std::exception&) {
  }
  return 0;
}
