// libFuzzer target: a capture folder's capture.yaml (nodes/stages/capture/capture.h)
// on any bytes, read as the ingest reads it.
#include <stdexcept>

#include "fuzz_input_file.h"
#include "nodes/stages/capture/capture.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  furrow::fuzz::as_file(data, size, "capture.yaml");
  try {
    (void)furrow::read_capture_info(furrow::fuzz::scratch());
  } catch (const std::exception&) {
  }
  return 0;
}
