#include "shaderlamps/render/gl_context.h"

#include <epoxy/egl.h>

#include <charconv>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>

#include "shaderlamps/core/error.h"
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

namespace {

// Whether the space-separated extension list names `extension` (whole, not as a prefix).
bool ListsExtension(const std::string& list, const std::string& extension) {
  std::istringstream names(list);
  for (std::string name; names >> name;) {
    if (name == extension) return true;
  }
  return false;
}

}  // namespace

bool EglDeviceInfo::IsSoftware() const { return ListsExtension(extensions, "EGL_MESA_device_software"); }

std::string EglDeviceInfo::Describe() const {
  if (IsSoftware()) return "software";
  return drm_device_file.empty() ? "device without a DRM file" : drm_device_file;
}

std::optional<int> ChooseEglDevice(const std::vector<EglDeviceInfo>& devices, const std::string& preference) {
  if (preference == "software") return std::nullopt;
  if (preference.empty() || preference == "auto") {
    for (size_t i = 0; i < devices.size(); ++i) {
      if (!devices[i].IsSoftware()) return static_cast<int>(i);
    }
    return std::nullopt;
  }
  std::string listed;
  for (size_t i = 0; i < devices.size(); ++i) listed += fmt::format("{}{}: {}", i == 0 ? "" : ", ", i, devices[i].Describe());
  const std::string known = devices.empty() ? "EGL lists no device" : fmt::format("EGL lists {}", listed);
  int index = -1;
  const char* end = preference.data() + preference.size();
  const auto [stop, error] = std::from_chars(preference.data(), end, index);
  if (error != std::errc() || stop != end || index < 0) {
    throw InputError(kGlDeviceVariable, fmt::format("'{}' is no device: expected auto, software or a device number ({})",
                                                    preference, known));
  }
  if (index >= static_cast<int>(devices.size())) {
    throw InputError(kGlDeviceVariable, fmt::format("there is no EGL device {} ({})", index, known));
  }
  return index;
}

std::string GlDeviceFromEnvironment() {
  const char* value = std::getenv(kGlDeviceVariable);
  return value != nullptr ? value : "";
}

struct HeadlessGlContext::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;

  // Initialises `egl_display` and makes a 4.5 core context on it, kept in this; returns
  // false with what failed in `error` (the display terminated again) where it cannot.
  bool Open(EGLDisplay egl_display, std::string* error) {
    EGLint major = 0, minor = 0;
    if (!eglInitialize(egl_display, &major, &minor)) {
      *error = fmt::format("eglInitialize failed (0x{:x})", eglGetError());
      return false;
    }
    if (!eglBindAPI(EGL_OPENGL_API)) {
      *error = "OpenGL API not available";
      eglTerminate(egl_display);
      return false;
    }
    const EGLint config_attributes[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
    EGLConfig config = nullptr;
    EGLint num_configs = 0;
    eglChooseConfig(egl_display, config_attributes, &config, 1, &num_configs);
    const EGLint context_attributes[] = {EGL_CONTEXT_MAJOR_VERSION, 4, EGL_CONTEXT_MINOR_VERSION, 5,
                                         EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
#ifndef NDEBUG
                                         EGL_CONTEXT_OPENGL_DEBUG, EGL_TRUE,
#endif
                                         EGL_NONE};
    const EGLContext made = eglCreateContext(egl_display, num_configs > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT,
                                             context_attributes);
    if (made == EGL_NO_CONTEXT) {
      *error = fmt::format("cannot create an OpenGL 4.5 core context (0x{:x})", eglGetError());
      eglTerminate(egl_display);
      return false;
    }
    display = egl_display;
    context = made;
    return true;
  }
};

namespace {

// EGL's devices (EGL_EXT_device_enumeration), none where it or EGL_EXT_platform_device is
// missing.
std::vector<EGLDeviceEXT> EglDevices() {
  if (!epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_device_enumeration") ||
      !epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_device")) {
    return {};
  }
  EGLint count = 0;
  if (!eglQueryDevicesEXT(0, nullptr, &count) || count <= 0) return {};
  std::vector<EGLDeviceEXT> devices(static_cast<size_t>(count));
  if (!eglQueryDevicesEXT(count, devices.data(), &count)) return {};
  devices.resize(static_cast<size_t>(count));
  return devices;
}

EglDeviceInfo InfoOf(EGLDeviceEXT device) {
  EglDeviceInfo info;
  const char* extensions = eglQueryDeviceStringEXT(device, EGL_EXTENSIONS);
  if (extensions != nullptr) info.extensions = extensions;
  if (ListsExtension(info.extensions, "EGL_EXT_device_drm")) {
    const char* file = eglQueryDeviceStringEXT(device, EGL_DRM_DEVICE_FILE_EXT);
    if (file != nullptr) info.drm_device_file = file;
  }
  return info;
}

}  // namespace

std::vector<EglDeviceInfo> ListEglDevices() {
  std::vector<EglDeviceInfo> infos;
  for (const EGLDeviceEXT device : EglDevices()) infos.push_back(InfoOf(device));
  return infos;
}

HeadlessGlContext::HeadlessGlContext(const std::string& device) : impl_(std::make_unique<Impl>()) {
  const std::vector<EGLDeviceEXT> devices = EglDevices();
  std::vector<EglDeviceInfo> infos;
  for (const EGLDeviceEXT d : devices) infos.push_back(InfoOf(d));  // as ListEglDevices
  const std::optional<int> chosen = ChooseEglDevice(infos, device);
  std::string error;
  if (chosen) {
    const std::string name = fmt::format("EGL device {} ({})", *chosen, infos[*chosen].Describe());
    const EGLDisplay display = eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[*chosen], nullptr);
    if (display == EGL_NO_DISPLAY) {
      error = fmt::format("no display (0x{:x})", eglGetError());
    } else if (impl_->Open(display, &error)) {
      MakeCurrent();
      EnableGlDebugOutput();
      LogDebug("OpenGL context on {}: {}", name, Description());
      return;
    }
    // A device the user named must be the one; the first GPU found may not give 4.5 core.
    if (!device.empty() && device != "auto") throw std::runtime_error(fmt::format("EGL: {}: {}", name, error));
    LogWarning("EGL: {} gives no OpenGL 4.5 core context ({}); rendering on the surfaceless platform instead "
               "({}=software says so without trying)",
               name, error, kGlDeviceVariable);
  }
  // The surfaceless platform (no display needed); else the default display.
  EGLDisplay display = EGL_NO_DISPLAY;
  if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless")) {
    display = eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  }
  if (display == EGL_NO_DISPLAY) display = eglGetDisplay(EGL_DEFAULT_DISPLAY);
  if (display == EGL_NO_DISPLAY) throw std::runtime_error("EGL: no display");
  if (!impl_->Open(display, &error)) throw std::runtime_error("EGL: " + error);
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
