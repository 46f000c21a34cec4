#include "shaderlamps/image/procedural_texture.h"

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

TEST(MakeProceduralTexture, EveryNameIsDeterministicAndInRange) {
  for (const std::string& name : ProceduralTextureNames()) {
    const auto a = MakeProceduralTexture(name, 32);
    const auto b = MakeProceduralTexture(name, 32);
    ASSERT_TRUE(a.has_value()) << name;
    EXPECT_EQ(a->values(), b->values()) << name;
    EXPECT_EQ(a->channels(), 3);
    float lo = 1, hi = 0;
    for (float v : a->values()) {
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    EXPECT_GE(lo, 0.f) << name;
    EXPECT_LE(hi, 1.f) << name;
    EXPECT_GT(hi - lo, 0.01f) << name << " should not be flat";
  }
  EXPECT_FALSE(MakeProceduralTexture("no_such_texture").has_value());
}

}  // namespace
}  // namespace shaderlamps
