// Test helper: what an X server shows in a window, read through Xlib. In its own file, as
// Xlib's macros (Success, None, Bool) collide with Eigen and GoogleTest.
#pragma once

#include "shaderlamps/image/image.h"

namespace shaderlamps {

// The window's pixels as 8-bit RGB (row 0 = top), from a 24-bit TrueColor screen; throws
// std::runtime_error if they cannot be read.
Image8 ReadX11Window(void* display, unsigned long window, int width, int height);

}  // namespace shaderlamps
