// Fnv1a64: the 64-bit FNV-1a hash (Fowler, Noll, Vo) of bytes fed in pieces, as 16 hex
// digits. It tells inputs apart (render.json's record of what frames were made from); it is
// not a cryptographic hash. Values go in as their bytes in memory (little-endian on every
// machine the project builds for), so the same values in the same order give the same digest.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

namespace shaderlamps {

class Fnv1a64 {
 public:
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

  uint64_t value() const { return state_; }
  std::string Hex() const;  // 16 lower-case hex digits

 private:
  uint64_t state_ = 0xcbf29ce484222325ull;  // the offset basis
};

}  // namespace shaderlamps
