#include "fuzz_util.h"
#include "shaderlamps/core/error.h"
#include "shaderlamps/image/image_io.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  shaderlamps::fuzz::LogInput(data, size);
  const std::string path = shaderlamps::fuzz::WriteInput(data, size, ".png");
  try {
    shaderlamps::ReadPng8(path);
    shaderlamps::ReadPng16(path);
  } catch (const shaderlamps::InputError&) {
  }
  return 0;
}
