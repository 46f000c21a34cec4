// What the mesh checks before Assimp (mesh_io.cc, fbx_check.cc) share: the grammar of a
// number as Assimp's text readers take one, and a file's word as an error message quotes it.
#pragma once

#include <cstddef>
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

}  // namespace shaderlamps
