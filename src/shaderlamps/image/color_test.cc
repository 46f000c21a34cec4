#include "shaderlamps/image/color.h"

#include <cmath>
#include <cstdio>

#include <gtest/gtest.h>

namespace shaderlamps {
namespace {

// The 34 test pairs of Sharma, Wu and Dalal (2005), Table 1: L1 a1 b1 L2 a2 b2 ΔE00.
constexpr double kSharmaPairs[34][7] = {
    {50.0000, 2.6772, -79.7751, 50.0000, 0.0000, -82.7485, 2.0425},
    {50.0000, 3.1571, -77.2803, 50.0000, 0.0000, -82.7485, 2.8615},
    {50.0000, 2.8361, -74.0200, 50.0000, 0.0000, -82.7485, 3.4412},
    {50.0000, -1.3802, -84.2814, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, -1.1848, -84.8006, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, -0.9009, -85.5211, 50.0000, 0.0000, -82.7485, 1.0000},
    {50.0000, 0.0000, 0.0000, 50.0000, -1.0000, 2.0000, 2.3669},
    {50.0000, -1.0000, 2.0000, 50.0000, 0.0000, 0.0000, 2.3669},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0009, 7.1792},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0010, 7.1792},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0011, 7.2195},
    {50.0000, 2.4900, -0.0010, 50.0000, -2.4900, 0.0012, 7.2195},
    {50.0000, -0.0010, 2.4900, 50.0000, 0.0009, -2.4900, 4.8045},
    {50.0000, -0.0010, 2.4900, 50.0000, 0.0010, -2.4900, 4.8045},
    {50.0000, -0.0010, 2.4900, 50.0000, 0.0011, -2.4900, 4.7461},
    {50.0000, 2.5000, 0.0000, 50.0000, 0.0000, -2.5000, 4.3065},
    {50.0000, 2.5000, 0.0000, 73.0000, 25.0000, -18.0000, 27.1492},
    {50.0000, 2.5000, 0.0000, 61.0000, -5.0000, 29.0000, 22.8977},
    {50.0000, 2.5000, 0.0000, 56.0000, -27.0000, -3.0000, 31.9030},
    {50.0000, 2.5000, 0.0000, 58.0000, 24.0000, 15.0000, 19.4535},
    {50.0000, 2.5000, 0.0000, 50.0000, 3.1736, 0.5854, 1.0000},
    {50.0000, 2.5000, 0.0000, 50.0000, 3.2972, 0.0000, 1.0000},
    {50.0000, 2.5000, 0.0000, 50.0000, 1.8634, 0.5757, 1.0000},
    {50.0000, 2.5000, 0.0000, 50.0000, 3.2592, 0.3350, 1.0000},
    {60.2574, -34.0099, 36.2677, 60.4626, -34.1751, 39.4387, 1.2644},
    {63.0109, -31.0961, -5.8663, 62.8187, -29.7946, -4.0864, 1.2630},
    {61.2901, 3.7196, -5.3901, 61.4292, 2.2480, -4.9620, 1.8731},
    {35.0831, -44.1164, 3.7933, 35.0232, -40.0716, 1.5901, 1.8645},
    {22.7233, 20.0904, -46.6940, 23.0331, 14.9730, -42.5619, 2.0373},
    {36.4612, 47.8580, 18.3852, 36.2715, 50.5065, 21.2231, 1.4146},
    {90.8027, -2.0831, 1.4410, 91.1528, -1.6435, 0.0447, 1.4441},
    {90.9257, -0.5406, -0.9208, 88.6381, -0.8985, -0.7239, 1.5381},
    {6.7747, -0.2908, -2.4247, 5.8714, -0.0985, -2.2286, 0.6377},
    {2.0776, 0.0795, -1.1350, 0.9033, -0.0636, -0.5514, 0.9082},
};

TEST(DeltaE2000, MatchesSharmaWuDalalTable) {
  for (int i = 0; i < 34; ++i) {
    const auto& p = kSharmaPairs[i];
    const Lab lab1{p[0], p[1], p[2]}, lab2{p[3], p[4], p[5]};
    // The published values are rounded to 4 decimals.
    EXPECT_NEAR(DeltaE2000(lab1, lab2), p[6], 0.5e-4 + 1e-9) << "pair " << i + 1;
    EXPECT_NEAR(DeltaE2000(lab2, lab1), p[6], 0.5e-4 + 1e-9) << "pair " << i + 1 << " swapped";
  }
}

TEST(Srgb, TransferRoundTripsAndHitsKnownPoints) {
  EXPECT_NEAR(SrgbToLinear(0.5), 0.214041, 1e-6);
  EXPECT_NEAR(LinearToSrgb(0.214041), 0.5, 1e-6);
  for (int i = 0; i <= 255; ++i) {
    EXPECT_NEAR(LinearToSrgb(SrgbToLinear(i / 255.0)), i / 255.0, 1e-12);
  }
}

TEST(LinearSrgbToLab, WhiteAndGrey) {
  const Lab white = LinearSrgbToLab(1, 1, 1);
  EXPECT_NEAR(white.L, 100.0, 1e-3);
  EXPECT_NEAR(white.a, 0.0, 1e-2);
  EXPECT_NEAR(white.b, 0.0, 1e-2);
  // Linear 0.18 grey is L* ≈ 49.5 (CIE: L* = 116 * 0.18^(1/3) - 16).
  EXPECT_NEAR(LinearSrgbToLab(0.18, 0.18, 0.18).L, 116.0 * std::cbrt(0.18) - 16.0, 1e-3);
}

TEST(EncodeSrgb8, DecodeInvertsEncode) {
  Image8 all(256, 1, 1);
  for (int i = 0; i < 256; ++i) all.at(i, 0) = static_cast<uint8_t>(i);
  const Image8 again = EncodeSrgb8(DecodeSrgb8(all));
  EXPECT_EQ(again.values(), all.values());
}

TEST(RoundTo8Bit, IsTheNearestLevelForEvery16BitValue) {
  Image16 all(65536, 1, 1);
  for (int v = 0; v < 65536; ++v) all.at(v, 0) = static_cast<uint16_t>(v);
  const Image8 rounded = RoundTo8Bit(all);
  const Image16 widened = WidenTo16Bit(rounded);
  for (int v = 0; v < 65536; ++v) {
    // The nearest of the 256 levels q * 257 (closed form: within half a level, 128.5).
    ASSERT_LE(std::abs(int(widened.at(v, 0)) - v), 128) << v;
    ASSERT_EQ(rounded.at(v, 0), static_cast<int>(std::lround(v / 257.0))) << v;
  }
  EXPECT_EQ(RoundTo8Bit(widened).values(), rounded.values());
}

TEST(DitherTo8Bit, FloorOrCeilingWithTheBlockMeanWithinAThirtySecondOfALevel) {
  // Every 16-bit value as a flat 4 x 4 block.
  for (int v = 0; v < 65536; ++v) {
    Image16 block(4, 4, 1, static_cast<uint16_t>(v));
    const Image8 dithered = DitherTo8Bit(block);
    const double level = v / 257.0;
    double mean = 0;
    for (uint8_t q : dithered.values()) {
      ASSERT_TRUE(q == std::floor(level) || q == std::ceil(level)) << v;
      mean += q / 16.0;
    }
    ASSERT_LE(std::abs(mean - level), 1.0 / 32 + 1e-9) << v;
    if (v % 257 == 0) {
      ASSERT_EQ(dithered.values(), RoundTo8Bit(block).values()) << "a level stays on it: " << v;
    }
  }
  // A ramp: the 4 x 4 box-filtered error of plain rounding reaches half a level, dithering's
  // stays within a thirty-second of one (banding against fine noise).
  Image16 ramp(1024, 4, 3);
  for (int y = 0; y < 4; ++y) {
    for (int x = 0; x < 1024; ++x) {
      for (int c = 0; c < 3; ++c) ramp.at(x, y, c) = static_cast<uint16_t>(20000 + 3 * x + 5 * c);
    }
  }
  const Image8 rounded = RoundTo8Bit(ramp), dithered = DitherTo8Bit(ramp);
  double worst_rounded = 0, worst_dithered = 0;
  for (int bx = 0; bx < 256; ++bx) {
    double exact = 0, mean_rounded = 0, mean_dithered = 0;
    for (int y = 0; y < 4; ++y) {
      for (int x = 4 * bx; x < 4 * bx + 4; ++x) {
        exact += ramp.at(x, y, 0) / 257.0 / 16;
        mean_rounded += rounded.at(x, y, 0) / 16.0;
        mean_dithered += dithered.at(x, y, 0) / 16.0;
      }
    }
    worst_rounded = std::max(worst_rounded, std::abs(mean_rounded - exact));
    worst_dithered = std::max(worst_dithered, std::abs(mean_dithered - exact));
  }
  std::printf("ramp, worst 4x4 block mean error: rounded %.3f, dithered %.3f of a level\n", worst_rounded, worst_dithered);
  EXPECT_GT(worst_rounded, 0.45);
  // The ramp rises 3 of 65535 per pixel, 0.035 of a level across a block, on top of 1/32.
  EXPECT_LT(worst_dithered, 1.0 / 32 + 0.035);
}

}  // namespace
}  // namespace shaderlamps
