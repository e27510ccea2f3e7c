// libFuzzer target: the .npy reader (base/io/npy.h) on any bytes.
#include <stdexcept>

#include "base/io/npy.h"
#include "fuzz_input_file.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const auto file = furrow::fuzz::as_file(data, size, "input.npy");
  try {
    (void)furrow::read_npy(file);
  } catch (const std::exception&) {
  }
  return 0;
}
