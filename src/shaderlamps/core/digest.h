// Digest64: the 64-bit XXH3 hash (xxHash, libxxhash) of bytes fed in pieces, as 16 hex
// digits. It tells inputs apart (render.json's record of what frames were made from, which
// hashes every texel of the project's textures: under 30 ms for a 4096 x 4096 RGB float
// texture on Machine D, where byte-wise FNV-1a took 325 ms; docs/performance.md); it is not a
// cryptographic hash. Values go in as their bytes in memory (little-endian on every machine
// the project builds for), so the same values in the same order give the same digest;
// feeding in pieces gives what one call on the concatenation gives.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace shaderlamps {

class Digest64 {
 public:
  Digest64();
  ~Digest64();
  Digest64(const Digest64&) = delete;
  Digest64& operator=(const Digest64&) = delete;

  void AddBytes(const void* data, size_t size);
  // A string with its length first, so that ("ab", "c") and ("a", "bc") differ.
  void AddString(std::string_view s);
  // One value of a type without padding (arithmetic, or Eigen's fixed-size vectors of them).
  template <typename T>
  void Add(const T& value) {
    static_assert(std::is_arithmetic_v<T> || std::is_class_v<T>);
    AddBytes(&value, sizeof(T));
  }
  // The elements of `values` with their count first.
  template <typename T>
  void AddVector(const std::vector<T>& values) {
    Add(static_cast<uint64_t>(values.size()));
    AddBytes(values.data(), values.size() * sizeof(T));
  }

  uint64_t value() const;  // of everything added so far
  std::string Hex() const;  // value() as 16 lower-case hex digits

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace shaderlamps
