// Texture lookups as OpenGL does them with GL_LINEAR and GL_REPEAT (no mipmaps): bilinear
// between texel centres at (i + 0.5) / size, wrapping in both directions. Texture coordinate
// v = 0 is the image's bottom row (row 0 is the top). The CPU preview, the shading reference
// and the digital twin all sample through this, so they agree with the GL renderer.
#pragma once

#include <array>

#include "shaderlamps/image/image.h"

namespace shaderlamps {

// The first three channels at (u, v). A gray (1-channel) or gray + alpha (2-channel) texture
// gives its gray in all three; alpha is never an albedo.
std::array<double, 3> SampleTextureBilinear(const ImageF& texture, double u, double v);

}  // namespace shaderlamps
