#include "shaderlamps/render/gl_context.h"

#include <epoxy/egl.h>

#include <stdexcept>

#include <fmt/format.h>

#include "shaderlamps/core/logging.h"
#include "shaderlamps/render/gl.h"

namespace shaderlamps {
namespace {

#ifndef NDEBUG
void GLAPIENTRY DebugCallback(GLenum, GLenum type, GLuint, GLenum severity, GLsizei, const GLchar* message, const void*) {
  if (severity == GL_DEBUG_SEVERITY_NOTIFICATION) return;
  if (type == GL_DEBUG_TYPE_ERROR) {
    LogError("GL: {}", message);
  } else {
    LogDebug("GL: {}", message);
  }
}
#endif

}  // namespace

void EnableGlDebugOutput() {
#ifndef NDEBUG
  glEnable(GL_DEBUG_OUTPUT);
  glEnable(GL_DEBUG_OUTPUT_SYNCHRONOUS);
  glDebugMessageCallback(DebugCallback, nullptr);
#endif
}

struct HeadlessGlContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

HeadlessGlContext::HeadlessGlContext() : impl_(std::make_unique<Impl>()) {
  // Prefer the surfaceless platform (no display needed); fall back to the default display.
  if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
    impl_->display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (impl_->display == EGL_NO_DISPLAY) impl_->display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (impl_->display == EGL_NO_DISPLAY) throw std::runtime_error("EGL: no display");
  EGLint major = 0, minor = 0;
  if (!eglInitialize(impl_->display, &major, &minor)) {
    throw std::runtime_error(fmt::format("EGL: eglInitialize failed (0x{:x})", eglGetError()));
  }
  if (!eglBindAPI(EGL_OPENGL_API)) throw std::runtime_error("EGL: OpenGL API not available");
  const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint num_configs = 0;
  eglChooseConfig(impl_->display, config_attributes, &config, 1, &num_configs);
  const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                       EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
#ifndef NDEBUG
                                       EGL_CONTEXT_OPENGL_DEBUG, EGL_TRUE,
#endif
                                       EGL_NONE};
  impl_->context = eglCreateContext(impl_->display, num_configs > 0 ? config : EGL_NO_CONFIG_KHR,
                                    EGL_NO_CONTEXT, context_attributes);
  if (impl_->context == EGL_NO_CONTEXT) {
    throw std::runtime_error(fmt::format("EGL: cannot create an OpenGL 4.5 core context (0x{:x})", eglGetError()));
  }
  MakeCurrent();
  EnableGlDebugOutput();
  LogDebug("OpenGL context: {}", Description());
}

HeadlessGlContext::~HeadlessGlContext() {
  if (impl_->display != EGL_NO_DISPLAY) {
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (impl_->context != EGL_NO_CONTEXT) eglDestroyContext(impl_->display, impl_->context);
    eglTerminate(impl_->display);
  }
}

void HeadlessGlContext::MakeCurrent() {
  if (!eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context)) {
    throw std::runtime_error(fmt::format("EGL: eglMakeCurrent failed (0x{:x})", eglGetError()));
  }
}

std::string CurrentGlDescription() {
  return fmt::format("{} | {} | {}", reinterpret_cast<const char*>(glGetString(GL_VENDOR)),
                     reinterpret_cast<const char*>(glGetString(GL_RENDERER)),
                     reinterpret_cast<const char*>(glGetString(GL_VERSION)));
}

std::string HeadlessGlContext::Description() const { return CurrentGlDescription(); }

}  // namespace shaderlamps
