// Colour: the sRGB transfer curve (IEC 61966-2-1), linear sRGB -> CIE XYZ -> CIELAB under
// D65, and the CIEDE2000 colour difference (CIE 142-2001, following Sharma, Wu and Dalal,
// "The CIEDE2000 colour-difference formula: implementation notes", 2005).
#pragma once

#include <cstdint>

#include "shaderlamps/image/image.h"

namespace shaderlamps {

struct Lab {
  double L = 0, a = 0, b = 0;
};

// Scalar transfer functions on [0, 1] (values outside are clamped first).
double SrgbToLinear(double encoded);
double LinearToSrgb(double linear);

// Linear sRGB (primaries BT.709, white D65) to CIELAB. `white_luminance` is the linear value
// that maps to L* = 100 (the display or exposure white).
Lab LinearSrgbToLab(double r, double g, double b, double white_luminance = 1.0);

// CIEDE2000 with parametric factors kL = kC = kH = 1.
double DeltaE2000(const Lab& lab1, const Lab& lab2);

// Image conversions. Encode: linear float (1-4 channels) -> sRGB 8-bit, with rounding and
// clamping; alpha (channel 4, or 2 of gray+alpha) is stored linearly. Decode: the inverse.
Image8 EncodeSrgb8(const ImageF& linear);
// The same after scaling the colour channels by `scale` (a preview with a chosen white).
Image8 EncodeSrgb8(const ImageF& linear, double scale);
ImageF DecodeSrgb8(const Image8& encoded);
ImageF DecodeSrgb16(const Image16& encoded);  // 16-bit sRGB code values (a 16-bit PNG)

// Bit depth of code values (no transfer curve). RoundTo8Bit: each 16-bit value to the nearest
// of the 256 8-bit levels, round(v / 257); WidenTo16Bit: v * 257, what ReadPng16 makes of an
// 8-bit file, so WidenTo16Bit(RoundTo8Bit(x)) is x quantised to 8 bits, and RoundTo8Bit of
// that gives the same 8-bit values back.
Image8 RoundTo8Bit(const Image16& image);
Image16 WidenTo16Bit(const Image8& image);
// Ordered dithering to 8 bits (4 x 4 Bayer matrix, tied to the pixel position): each value
// v / 257 becomes its floor or its ceiling, so that over every aligned 4 x 4 block of equal
// values the mean is within 1/32 of a level of v / 257; values on a level stay on it. Smooth
// gradients (blend ramps, dark tones) then show fine noise instead of bands.
// render/shaders/present.frag does the same on the GPU (GlWindow::Present).
Image8 DitherTo8Bit(const Image16& image);

}  // namespace shaderlamps
