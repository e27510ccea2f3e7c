// libFuzzer target: the OBJ reader (nodes/stages/mesh_io/obj_reader.h) on any bytes.
#include <stdexcept>

#include "fuzz_input_file.h"
#include "nodes/stages/mesh_io/obj_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = furrow::fuzz::as_file(data, size, "input.obj");
  try {
    furrow::MeshReadReport report;
    (void)furrow::read_obj(file, {}, &report);
  } catch (const std::exception&) {
    // a clear refusal is a correct answer
  }
  return 0;
}
