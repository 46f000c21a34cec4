#include "shaderlamps/core/digest.h"

#include <fmt/format.h>

namespace shaderlamps {

void Fnv1a64::AddBytes(const void* data, size_t size) {
  constexpr uint64_t kPrime = 0x100000001b3ull;
  const unsigned char* bytes = static_cast<const unsigned char*>(data);
  uint64_t h = state_;
  for (size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * kPrime;
  state_ = h;
}

void Fnv1a64::AddString(std::string_view s) {
  Add(static_cast<uint64_t>(s.size()));
  AddBytes(s.data(), s.size());
}

std::string Fnv1a64::Hex() const { return fmt::format("{:016x}", state_); }

}  // namespace shaderlamps
