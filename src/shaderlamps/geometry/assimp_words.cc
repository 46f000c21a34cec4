#include "shaderlamps/geometry/assimp_words.h"

#include <algorithm>
#include <cctype>

#include <fmt/format.h>

namespace shaderlamps {

bool IsAssimpNumber(std::string_view word) {
  if (word.empty()) return false;
  size_t i = word[0] == '-' || word[0] == '+' ? 1 : 0;
  const std::string_view unsigned_word = word.substr(i);
  for (const std::string_view special : {"nan", "inf", "infinity"}) {
    if (unsigned_word.size() == special.size() &&
        std::equal(special.begin(), special.end(), unsigned_word.begin(),
                   [](char a, char b) { return a == std::tolower(static_cast<unsigned char>(b)); })) {
      return true;
    }
  }
  const auto digits = [&] {
    const size_t start = i;
    while (i < word.size() && word[i] >= '0' && word[i] <= '9') ++i;
    return i - start;
  };
  size_t mantissa = digits();
  if (i < word.size() && (word[i] == '.' || word[i] == ',')) {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < word.size() && (word[i] == 'e' || word[i] == 'E')) {
    ++i;
    if (i < word.size() && (word[i] == '-' || word[i] == '+')) ++i;
    if (digits() == 0) return false;
  }
  return i == word.size();
}

std::string ForMessage(std::string_view token, size_t max_length) {
  std::string out;
  for (const char c : token.substr(0, max_length)) {
    const auto byte = static_cast<unsigned char>(c);
    out += byte >= 0x20 && byte < 0x7f ? std::string(1, c) : fmt::format("\\x{:02x}", byte);
  }
  return token.size() > max_length ? out + "..." : out;
}

}  // namespace shaderlamps
