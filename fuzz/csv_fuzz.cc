#include <string>

#include "fuzz_util.h"

#include "shaderlamps/core/csv.h"
#include "shaderlamps/core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  shaderlamps::fuzz::LogInput(data, size);
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const shaderlamps::CsvTable table = shaderlamps::ParseCsv(text, "fuzz.csv");
    for (const auto& row : table.rows) {
      for (size_t c = 0; c < row.fields.size(); ++c) {
        try {
          table.GetDouble(row, static_cast<int>(c));
        } catch (const shaderlamps::InputError&) {
        }
      }
    }
  } catch (const shaderlamps::InputError&) {
  }
  return 0;
}
