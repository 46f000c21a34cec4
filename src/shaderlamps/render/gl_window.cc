#include "shaderlamps/render/gl_window.h"

#include <optional>
#include <stdexcept>

#include <fmt/format.h>

// epoxy before GLFW, which then includes no GL header of its own.
#include "shaderlamps/render/gl.h"
#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#if defined(__linux__)
#define GLFW_EXPOSE_NATIVE_X11
#include <GLFW/glfw3native.h>
#endif

#include "shaderlamps/core/check.h"
#include "shaderlamps/core/logging.h"
#include "shaderlamps/render/gl_context.h"
#include "shaderlamps/render/gl_objects.h"

namespace shaderlamps {
namespace {

// GLFW reports errors through a callback; the last one is kept for the exception text.
std::string& LastGlfwError() {
  static std::string error;
  return error;
}

void OnGlfwError(int code, const char* description) {
  LastGlfwError() = fmt::format("{} (GLFW error 0x{:x})", description, code);
}

// GLFW is initialised while any GlWindow exists (GLFW is used from one thread only).
int& OpenWindows() {
  static int count = 0;
  return count;
}

void ReleaseGlfw() {
  if (--OpenWindows() == 0) glfwTerminate();
}

[[noreturn]] void ThrowGlfw(const std::string& what) {
  const std::string detail = LastGlfwError().empty() ? std::string("no detail") : LastGlfwError();
  throw std::runtime_error(fmt::format("window: {}: {}", what, detail));
}

}  // namespace

struct GlWindow::Impl {
  GLFWwindow* window = nullptr;
  int width = 0, height = 0;
  // Present()'s frame texture (RGBA16, rows top first) and the framebuffer that reads it;
  // made on first use, in this window's context.
  std::optional<GlTexture> frame;
  std::optional<GlFramebuffer> frame_framebuffer;
  int frame_width = 0, frame_height = 0;
};

GlWindow::GlWindow(const GlWindowOptions& options) : impl_(std::make_unique<Impl>()) {
  LastGlfwError().clear();
  glfwSetErrorCallback(OnGlfwError);
  if (OpenWindows() == 0 && !glfwInit()) {
    ThrowGlfw("cannot initialise GLFW (is there a display? DISPLAY or WAYLAND_DISPLAY)");
  }
  ++OpenWindows();
  GLFWmonitor* monitor = nullptr;
  int width = options.width, height = options.height;
  if (options.monitor >= 0) {
    int count = 0;
    GLFWmonitor** monitors = glfwGetMonitors(&count);
    if (options.monitor >= count) {
      ReleaseGlfw();
      throw std::runtime_error(fmt::format("window: no monitor {} (the display has {})", options.monitor, count));
    }
    monitor = monitors[options.monitor];
    const GLFWvidmode* mode = glfwGetVideoMode(monitor);
    width = mode->width;
    height = mode->height;
  } else if (width <= 0 || height <= 0) {
    ReleaseGlfw();
    throw std::runtime_error(fmt::format("window: size {}x{}, expected positive", width, height));
  }
  glfwWindowHint(GLFW_CONTEXT_VERSION_MAJOR, 4);
  glfwWindowHint(GLFW_CONTEXT_VERSION_MINOR, 5);
  glfwWindowHint(GLFW_OPENGL_PROFILE, GLFW_OPENGL_CORE_PROFILE);
  glfwWindowHint(GLFW_OPENGL_FORWARD_COMPAT, GLFW_TRUE);
  glfwWindowHint(GLFW_RESIZABLE, GLFW_FALSE);
#ifndef NDEBUG
  glfwWindowHint(GLFW_OPENGL_DEBUG_CONTEXT, GLFW_TRUE);
#endif
  impl_->window = glfwCreateWindow(width, height, options.title.c_str(), monitor, nullptr);
  if (impl_->window == nullptr) {
    ReleaseGlfw();
    ThrowGlfw("cannot open a window with an OpenGL 4.5 core context");
  }
  if (monitor == nullptr && options.x >= 0 && options.y >= 0) glfwSetWindowPos(impl_->window, options.x, options.y);
  MakeCurrent();
  glfwSwapInterval(options.vsync ? 1 : 0);
  glfwGetFramebufferSize(impl_->window, &impl_->width, &impl_->height);
  EnableGlDebugOutput();
  LogDebug("window {}x{}: {}", impl_->width, impl_->height, Description());
}

GlWindow::~GlWindow() {
  if (impl_->window == nullptr) return;
  // The GL objects go while their context is current, then the window with its context.
  MakeCurrent();
  impl_->frame_framebuffer.reset();
  impl_->frame.reset();
  glfwDestroyWindow(impl_->window);
  ReleaseGlfw();
}

void GlWindow::MakeCurrent() { glfwMakeContextCurrent(impl_->window); }

int GlWindow::width() const { return impl_->width; }
int GlWindow::height() const { return impl_->height; }

std::string GlWindow::Description() const {
  return fmt::format("{} | {} | {}", reinterpret_cast<const char*>(glGetString(GL_VENDOR)),
                     reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
                     reinterpret_cast<const char*>(glGetString(GL_VERSION)));
}

void GlWindow::Present(const Image16& frame) {
  SL_CHECK_MSG(frame.width() == impl_->width && frame.height() == impl_->height && frame.channels() == 3,
               "Present: a {}x{}x{} frame for a {}x{} RGB window", frame.width(), frame.height(), frame.channels(),
               impl_->width, impl_->height);
  MakeCurrent();
  if (!impl_->frame || impl_->frame_width != frame.width() || impl_->frame_height != frame.height()) {
    impl_->frame_framebuffer.reset();
    impl_->frame.emplace();
    glTextureStorage2D(impl_->frame->id(), 1, GL_RGBA16, frame.width(), frame.height());
    impl_->frame_framebuffer.emplace();
    glNamedFramebufferTexture(impl_->frame_framebuffer->id(), GL_COLOR_ATTACHMENT0, impl_->frame->id(), 0);
    glNamedFramebufferReadBuffer(impl_->frame_framebuffer->id(), GL_COLOR_ATTACHMENT0);
    impl_->frame_width = frame.width();
    impl_->frame_height = frame.height();
  }
  // The image's rows as they are (texel row y = image row y), in one call; the blit below
  // turns them over into GL's bottom-up window.
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(impl_->frame->id(), 0, 0, 0, frame.width(), frame.height(), GL_RGB, GL_UNSIGNED_SHORT,
                      frame.data());
  glDisable(GL_DITHER);
  glDisable(GL_FRAMEBUFFER_SRGB);
  const int w = frame.width(), h = frame.height();
  glBlitNamedFramebuffer(impl_->frame_framebuffer->id(), 0, 0, 0, w, h, 0, h, w, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  glfwSwapBuffers(impl_->window);
}

bool GlWindow::PollEventsAndShouldClose() {
  glfwPollEvents();
  return glfwWindowShouldClose(impl_->window) == GLFW_TRUE;
}

void* GlWindow::NativeDisplay() const {
#if defined(GLFW_EXPOSE_NATIVE_X11)
  return glfwGetX11Display();
#else
  return nullptr;
#endif
}

unsigned long GlWindow::NativeWindow() const {
#if defined(GLFW_EXPOSE_NATIVE_X11)
  return glfwGetX11Window(impl_->window);
#else
  return 0;
#endif
}

}  // namespace shaderlamps
