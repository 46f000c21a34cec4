// Image quality metrics between a perceived and a target image, optionally over a mask
// (1-channel, nonzero = pixel counts): PSNR, SSIM (Wang, Bovik, Sheikh, Simoncelli 2004:
// 11x11 Gaussian window, sigma 1.5, K1 = 0.01, K2 = 0.03) and a CIEDE2000 map.
#pragma once

#include "shaderlamps/image/image.h"

namespace shaderlamps {

// Peak signal-to-noise ratio in dB over all channels of the masked pixels.
// Preconditions: same shape; mask (if given) 1-channel of the same size with at least one
// nonzero pixel. Identical images give +infinity.
double Psnr(const ImageF& a, const ImageF& b, const Image8* mask = nullptr, double peak = 1.0);

// Mean SSIM over the masked pixels, averaged over channels. The window is applied to the
// whole image (pixels outside the mask still feed their neighbours' windows).
double Ssim(const ImageF& a, const ImageF& b, const Image8* mask = nullptr, double peak = 1.0);

// Per-pixel CIEDE2000 between two linear-sRGB images (3 channels); `white` maps to L* = 100.
ImageF DeltaE2000Map(const ImageF& a, const ImageF& b, double white = 1.0);

}  // namespace shaderlamps
