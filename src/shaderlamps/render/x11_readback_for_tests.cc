#include "shaderlamps/render/x11_readback_for_tests.h"

#include <stdexcept>

#include <X11/Xlib.h>
#include <X11/Xutil.h>

namespace shaderlamps {

Image8 ReadX11Window(void* display_handle, unsigned long window, int width, int height) {
  Display* display = static_cast<Display*>(display_handle);
  if (display == nullptr) throw std::runtime_error("X11: no display");
  XSync(display, False);
  XImage* shown = XGetImage(display, window, 0, 0, width, height, AllPlanes, ZPixmap);
  if (shown == nullptr) throw std::runtime_error("X11: XGetImage failed");
  if (shown->bits_per_pixel != 32 || shown->red_mask != 0xff0000 || shown->green_mask != 0xff00 ||
      shown->blue_mask != 0xff) {
    XDestroyImage(shown);
    throw std::runtime_error("X11: expected a 24-bit TrueColor screen");
  }
  Image8 out(width, height, 3);
  for (int y = 0; y < height; ++y) {
    for (int x = 0; x < width; ++x) {
      const unsigned long pixel = XGetPixel(shown, x, y);
      out.at(x, y, 0) = static_cast<uint8_t>((pixel >> 16) & 0xff);
      out.at(x, y, 1) = static_cast<uint8_t>((pixel >> 8) & 0xff);
      out.at(x, y, 2) = static_cast<uint8_t>(pixel & 0xff);
    }
  }
  XDestroyImage(shown);
  return out;
}

}  // namespace shaderlamps
