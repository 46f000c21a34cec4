// A headless OpenGL 4.5 core context through EGL: on a GPU where the machine has one (an EGL
// device of its driver: NVIDIA's, or Mesa's for AMD and Intel render nodes), else Mesa's
// surfaceless platform (llvmpipe on the CPU). The renderer itself only needs *a* current 4.5
// context, so the live runtime can use its window's context instead.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace shaderlamps {

// In debug builds, routes the current context's GL debug messages to the log (errors as
// errors); does nothing in release builds. The contexts here call it when they are made.
void EnableGlDebugOutput();

// "vendor | renderer | version" of the current context.
std::string CurrentGlDescription();

// The environment variable that picks the device a HeadlessGlContext renders on:
//   unset, empty or "auto"  the first EGL device that is no software renderer (a GPU), else
//                           Mesa's surfaceless platform;
//   "software"              Mesa's surfaceless platform (llvmpipe), whatever GPUs there are;
//   a number N              EGL device N (EGL_EXT_device_enumeration's order).
inline constexpr char kGlDeviceVariable[] = "SHADERLAMPS_GL_DEVICE";

// What EGL_EXT_device_query says of one EGL device.
struct EglDeviceInfo {
  std::string extensions;       // the device's EGL_EXTENSIONS
  std::string drm_device_file;  // EGL_DRM_DEVICE_FILE_EXT ("/dev/dri/card0"), empty where none
  // Mesa's software device (EGL_MESA_device_software): llvmpipe, no GPU.
  bool IsSoftware() const;
  // "software" or its DRM file, else "device without a DRM file".
  std::string Describe() const;
};

// The device `preference` (kGlDeviceVariable's value) picks among `devices`: its index, or
// nullopt for the surfaceless platform. Throws InputError naming kGlDeviceVariable for a
// value that is none of the above or a device that is not there.
std::optional<int> ChooseEglDevice(const std::vector<EglDeviceInfo>& devices, const std::string& preference);

// The EGL devices of this machine, in the order device numbers count (none where EGL lacks
// EGL_EXT_device_enumeration or EGL_EXT_platform_device).
std::vector<EglDeviceInfo> ListEglDevices();

// kGlDeviceVariable's value, empty where it is unset.
std::string GlDeviceFromEnvironment();

class HeadlessGlContext {
 public:
  // Creates the context on the device `device` picks (kGlDeviceVariable's values) and makes
  // it current on this thread. Where "auto" picked a GPU that gives no 4.5 core context, it
  // warns and falls back to the surfaceless platform. Throws InputError for a bad `device`,
  // std::runtime_error naming the failing EGL step when no context can be made.
  explicit HeadlessGlContext(const std::string& device = GlDeviceFromEnvironment());
  ~HeadlessGlContext();
  HeadlessGlContext(const HeadlessGlContext&) = delete;
  HeadlessGlContext& operator=(const HeadlessGlContext&) = delete;

  void MakeCurrent();
  // "vendor | renderer | version".
  std::string Description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace shaderlamps
