#include <string>

#include "fuzz_util.h"

#include "shaderlamps/core/error.h"
#include "shaderlamps/core/json.h"
#include "shaderlamps/scene/project.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  shaderlamps::fuzz::LogInput(data, size);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const nlohmann::json json = shaderlamps::ParseJson(text, "fuzz.json");
    shaderlamps::ProjectFromJson(json, "fuzz.json", "/nonexistent");
  } catch (const shaderlamps::InputError&) {
  }
  return 0;
}
