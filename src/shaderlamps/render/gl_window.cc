#include "shaderlamps/render/gl_window.h"

#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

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
#include "shaderlamps/render/program_variants.h"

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
  // Dithering to the framebuffer: asked for, and the framebuffer has 8 bits per channel.
  bool dither = false;
  // Present()'s frame texture (rows top first: RGBA16UI read by present.frag when
  // dithering, RGBA16 read by a blit otherwise), the framebuffer a blit reads it through, and
  // the dithering program with its empty vertex array; made on first use, in this window's
  // context.
  std::optional<GlTexture> frame;
  std::optional<GlFramebuffer> frame_framebuffer;
  std::optional<GlProgram> present;
  std::optional<GlVertexArray> empty_vao;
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
  GLint red_bits = 0, green_bits = 0, blue_bits = 0;
  glGetNamedFramebufferAttachmentParameteriv(0, GL_BACK_LEFT, GL_FRAMEBUFFER_ATTACHMENT_RED_SIZE, &red_bits);
  glGetNamedFramebufferAttachmentParameteriv(0, GL_BACK_LEFT, GL_FRAMEBUFFER_ATTACHMENT_GREEN_SIZE, &green_bits);
  glGetNamedFramebufferAttachmentParameteriv(0, GL_BACK_LEFT, GL_FRAMEBUFFER_ATTACHMENT_BLUE_SIZE, &blue_bits);
  impl_->dither = options.dither && red_bits == 8 && green_bits == 8 && blue_bits == 8;
  LogDebug("window {}x{}: {}", impl_->width, impl_->height, Description());
}

GlWindow::~GlWindow() {
  if (impl_->window == nullptr) return;
  // The GL objects go while their context is current, then the window with its context.
  MakeCurrent();
  impl_->empty_vao.reset();
  impl_->present.reset();
  impl_->frame_framebuffer.reset();
  impl_->frame.reset();
  glfwDestroyWindow(impl_->window);
  ReleaseGlfw();
}

void GlWindow::MakeCurrent() { glfwMakeContextCurrent(impl_->window); }

int GlWindow::width() const { return impl_->width; }
int GlWindow::height() const { return impl_->height; }

std::string GlWindow::Description() const { return CurrentGlDescription(); }

void GlWindow::Present(const Image16& frame) {
  SL_CHECK_MSG(frame.width() == impl_->width && frame.height() == impl_->height && frame.channels() == 3,
               "Present: a {}x{}x{} frame for a {}x{} RGB window", frame.width(), frame.height(), frame.channels(),
               impl_->width, impl_->height);
  MakeCurrent();
  const int w = frame.width(), h = frame.height();
  if (!impl_->frame || impl_->frame_width != w || impl_->frame_height != h) {
    impl_->frame_framebuffer.reset();
    impl_->frame.emplace();
    glTextureStorage2D(impl_->frame->id(), 1, impl_->dither ? GL_RGBA16UI : GL_RGBA16, w, h);
    glTextureParameteri(impl_->frame->id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);  // complete as an integer texture
    glTextureParameteri(impl_->frame->id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
    if (impl_->dither) {
      if (!impl_->present) impl_->present.emplace(CompileProgram(PresentProgramVariant()));
      if (!impl_->empty_vao) impl_->empty_vao.emplace();
    } else {
      impl_->frame_framebuffer.emplace();
      glNamedFramebufferTexture(impl_->frame_framebuffer->id(), GL_COLOR_ATTACHMENT0, impl_->frame->id(), 0);
      glNamedFramebufferReadBuffer(impl_->frame_framebuffer->id(), GL_COLOR_ATTACHMENT0);
    }
    impl_->frame_width = w;
    impl_->frame_height = h;
  }
  // The image's rows as they are (texel row y = image row y), in one call; both ways below
  // turn them over into GL's bottom-up window.
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage2D(impl_->frame->id(), 0, 0, 0, w, h, impl_->dither ? GL_RGB_INTEGER : GL_RGB, GL_UNSIGNED_SHORT,
                      frame.data());
  glDisable(GL_DITHER);
  glDisable(GL_FRAMEBUFFER_SRGB);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (impl_->dither) {
    glViewport(0, 0, w, h);
    glDisable(GL_DEPTH_TEST);
    glDisable(GL_BLEND);
    impl_->present->Use();
    glProgramUniform1i(impl_->present->id(), impl_->present->Location("frame"), 0);
    glBindTextureUnit(0, impl_->frame->id());
    glBindVertexArray(impl_->empty_vao->id());
    glDrawArrays(GL_TRIANGLES, 0, 3);
    glBindVertexArray(0);
  } else {
    glBlitNamedFramebuffer(impl_->frame_framebuffer->id(), 0, 0, 0, w, h, 0, h, w, 0, GL_COLOR_BUFFER_BIT, GL_NEAREST);
  }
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
