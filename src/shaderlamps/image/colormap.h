// Colour maps for people looking at scalar images (weights, ΔE): a perceptual ramp from dark
// blue through teal to yellow, sRGB-encoded.
#pragma once

#include <array>

#include "shaderlamps/image/image.h"

namespace shaderlamps {

// sRGB-encoded colour of t in [0, 1] (clamped).
std::array<double, 3> RampColor(double t);

// 1-channel `values` mapped from [lo, hi] to the ramp; pixels with mask 0 (if given) black.
Image8 ColorMap(const ImageF& values, double lo, double hi, const Image8* mask = nullptr);

}  // namespace shaderlamps
