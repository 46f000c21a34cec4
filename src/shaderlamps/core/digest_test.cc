#include "shaderlamps/core/digest.h"

#include <string>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

// XXH3-64 (seed 0) of "", "a" and "foobar", as the xxHash project's own xxhsum -H3 gives them;
// fed in pieces, the same as at once.
TEST(Digest64, MatchesXxh3OfTheConcatenation) {
  EXPECT_EQ(Digest64().value(), 0x2d06800538d394c2ull);
  EXPECT_EQ(Digest64().Hex(), "2d06800538d394c2");
  Digest64 a;
  a.AddBytes("a", 1);
  EXPECT_EQ(a.value(), 0xe6c632b61e964e1full);
  Digest64 foobar;
  foobar.AddBytes("foo", 3);
  foobar.AddBytes("", 0);
  foobar.AddBytes("bar", 3);
  EXPECT_EQ(foobar.value(), 0xd78fda63144c5c84ull);
  // Beyond XXH3's 240-byte short-input path and its internal buffer, in uneven pieces.
  std::string long_text;
  for (int i = 0; i < 5000; ++i) long_text += static_cast<char>('a' + i % 26);
  Digest64 whole, pieces;
  whole.AddBytes(long_text.data(), long_text.size());
  for (size_t at = 0, step = 1; at < long_text.size(); at += step, step = step * 3 % 997 + 1) {
    pieces.AddBytes(long_text.data() + at, std::min(step, long_text.size() - at));
  }
  EXPECT_EQ(pieces.value(), whole.value());
}

// Strings and vectors go in with their length, so a split in another place differs.
TEST(Digest64, LengthsSeparateThePieces) {
  Digest64 ab_c, a_bc;
  ab_c.AddString("ab");
  ab_c.AddString("c");
  a_bc.AddString("a");
  a_bc.AddString("bc");
  EXPECT_NE(ab_c.value(), a_bc.value());
  Digest64 one, two;
  one.AddVector(std::vector<int>{1, 2});
  one.AddVector(std::vector<int>{});
  two.AddVector(std::vector<int>{1});
  two.AddVector(std::vector<int>{2});
  EXPECT_NE(one.value(), two.value());
}

}  // namespace
}  // namespace shaderlamps
