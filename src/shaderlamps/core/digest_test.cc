#include "shaderlamps/core/digest.h"

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

// The published FNV-1a 64 test vectors (Noll's fnv test suite: "", "a", "foobar").
TEST(Fnv1a64, MatchesThePublishedTestVectors) {
  EXPECT_EQ(Fnv1a64().value(), 0xcbf29ce484222325ull);
  Fnv1a64 a;
  a.AddBytes("a", 1);
  EXPECT_EQ(a.value(), 0xaf63dc4c8601ec8cull);
  Fnv1a64 foobar;
  foobar.AddBytes("foo", 3);  // in pieces: the same as at once
  foobar.AddBytes("bar", 3);
  EXPECT_EQ(foobar.value(), 0x85944171f73967e8ull);
  EXPECT_EQ(foobar.Hex(), "85944171f73967e8");
}

// Strings and vectors go in with their length, so a split in another place differs.
TEST(Fnv1a64, LengthsSeparateThePieces) {
  Fnv1a64 ab_c, a_bc;
  ab_c.AddString("ab");
  ab_c.AddString("c");
  a_bc.AddString("a");
  a_bc.AddString("bc");
  EXPECT_NE(ab_c.value(), a_bc.value());
  Fnv1a64 one, two;
  one.AddVector(std::vector<int>{1, 2});
  one.AddVector(std::vector<int>{});
  two.AddVector(std::vector<int>{1});
  two.AddVector(std::vector<int>{2});
  EXPECT_NE(one.value(), two.value());
}

}  // namespace
}  // namespace shaderlamps
