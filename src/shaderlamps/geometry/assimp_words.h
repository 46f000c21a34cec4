// What the mesh checks before Assimp (mesh_io.cc, fbx_check.cc) share: the grammar of a
// number as Assimp's text readers take one, a file's word as an error message quotes it, and
// the little-endian words of binary files.
#pragma once

#include <bit>
#include <cstddef>
#include <cstring>
#include <string>
#include <string_view>

namespace shaderlamps {

// Whether `word` is one number whole as Assimp's fast_atof reads one (its OBJ, STL and FBX
// readers alike): a sign, digits, a decimal point (or comma) and digits, an exponent; or nan
// or inf (refused later as not finite).
bool IsAssimpNumber(std::string_view word);

// `token` for an error message: bytes outside printable ASCII as \xNN, at most `max_length`
// characters of it (then "...").
std::string ForMessage(std::string_view token, size_t max_length = 24);

// The little-endian T (an integer or a float) at byte `at` of `bytes`, which holds at least
// at + sizeof(T): binary glTF's header words, a binary STL's facet count, binary FBX records.
template <typename T>
T LittleEndian(std::string_view bytes, size_t at) {
  static_assert(std::endian::native == std::endian::little, "binary files are read as little-endian words");
  T value;
  std::memcpy(&value, bytes.data() + at, sizeof(T));
  return value;
}

}  // namespace shaderlamps
