// A window with an OpenGL 4.5 core context (GLFW): where a live show puts a projector's frames.
// ProjectorRenderer draws in its context as in HeadlessGlContext's (it needs only a current
// 4.5 context), and Present() shows a frame in the window pixel for pixel. Needs a display
// (an X server or Wayland compositor; tests run under Xvfb).
#pragma once

#include <memory>
#include <string>

#include "shaderlamps/image/image.h"

namespace shaderlamps {

struct GlWindowOptions {
  int width = 1024;
  int height = 768;
  std::string title = "shaderlamps";
  // Top-left corner on the desktop (a projector's output within a desktop that spans
  // several); negative: where the window system puts it.
  int x = -1;
  int y = -1;
  // -1: a window on the desktop; i >= 0: full screen on monitor i at its current video mode
  // (the projector's output), the frame size then being the monitor's.
  int monitor = -1;
  bool vsync = true;  // Present() waits for the display's refresh
  // On an 8-bit framebuffer, Present() dithers 16-bit frames as image/color.h DitherTo8Bit
  // does (what the display shows equals DitherTo8Bit(frame)); false: GL rounds each value.
  bool dither = true;
};

class GlWindow {
 public:
  // Opens the window and makes its context current on this thread. Throws
  // std::runtime_error naming what failed (no display, no such monitor, no 4.5 core context).
  // Several windows (one per projector output) may be open at once, each with its own
  // context: a renderer draws in the context it was made in. Windows are made, used and
  // closed on one thread (GLFW's rule).
  explicit GlWindow(const GlWindowOptions& options = {});
  ~GlWindow();
  GlWindow(const GlWindow&) = delete;
  GlWindow& operator=(const GlWindow&) = delete;

  void MakeCurrent();
  // The default framebuffer's size in pixels (a frame Present() shows must have it).
  int width() const;
  int height() const;
  // "vendor | renderer | version" of the current context (this window's after MakeCurrent).
  std::string Description() const;

  // Shows drive values (RGB, row 0 = top, the window's size; Image16 as ProjectorRenderer
  // encodes them) 1:1 in the window and swaps buffers; leaves this window's context current.
  // The framebuffer has the display's depth (8 bits per channel on most);
  // GlWindowOptions::dither says how 16-bit values get there.
  void Present(const Image16& frame);

  // Handles pending window events; true once the user asked to close the window.
  bool PollEventsAndShouldClose();

  // The native handles (X11: Display* and Window), for tests that read what the display
  // shows; null / 0 on other platforms.
  void* NativeDisplay() const;
  unsigned long NativeWindow() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shaderlamps
