#include "shaderlamps/core/digest.h"

#include <xxhash.h>

#include <fmt/format.h>

#include "shaderlamps/core/check.h"

namespace shaderlamps {

struct Digest64::State {
  XXH3_state_t* xxh = XXH3_createState();
  ~State() { XXH3_freeState(xxh); }
};

Digest64::Digest64() : state_(std::make_unique<State>()) {
  SL_CHECK(state_->xxh != nullptr);
  SL_CHECK(XXH3_64bits_reset(state_->xxh) == XXH_OK);
}

Digest64::~Digest64() = default;

void Digest64::AddBytes(const void* data, size_t size) {
  if (size == 0) return;
  SL_CHECK(XXH3_64bits_update(state_->xxh, data, size) == XXH_OK);
}

void Digest64::AddString(std::string_view s) {
  Add(static_cast<uint64_t>(s.size()));
  AddBytes(s.data(), s.size());
}

uint64_t Digest64::value() const { return XXH3_64bits_digest(state_->xxh); }

std::string Digest64::Hex() const { return fmt::format("{:016x}", value()); }

}  // namespace shaderlamps
