#include "shaderlamps/render/gl_context.h"

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "shaderlamps/core/error.h"

namespace shaderlamps {
namespace {

// What EGL says of Mesa's software device and of two GPUs (NVIDIA's driver lists its devices
// before Mesa's where both are installed; glvnd puts the vendors in that order).
const EglDeviceInfo kSoftware{"EGL_MESA_device_software EGL_EXT_device_drm_render_node", ""};
const EglDeviceInfo kNvidia{"EGL_NV_device_cuda EGL_EXT_device_drm EGL_EXT_device_drm_render_node", "/dev/dri/card1"};
const EglDeviceInfo kRadeon{"EGL_EXT_device_drm EGL_EXT_device_drm_render_node", "/dev/dri/card0"};

TEST(ChooseEglDevice, AutoTakesTheFirstGpuElseTheSurfacelessPlatform) {
  for (const std::string automatic : {"", "auto"}) {
    EXPECT_EQ(ChooseEglDevice({kNvidia, kSoftware}, automatic), 0);
    EXPECT_EQ(ChooseEglDevice({kSoftware, kRadeon, kNvidia}, automatic), 1);
    EXPECT_EQ(ChooseEglDevice({kSoftware}, automatic), std::nullopt);
    EXPECT_EQ(ChooseEglDevice({}, automatic), std::nullopt);
  }
  EXPECT_TRUE(kSoftware.IsSoftware());
  EXPECT_FALSE(kNvidia.IsSoftware());
  // The extension's name alone, not a longer one that starts with it.
  EXPECT_FALSE((EglDeviceInfo{"EGL_MESA_device_software_not", ""}).IsSoftware());
}

TEST(ChooseEglDevice, SoftwareOrANumberIsTheUsersChoice) {
  EXPECT_EQ(ChooseEglDevice({kNvidia, kSoftware}, "software"), std::nullopt);
  EXPECT_EQ(ChooseEglDevice({}, "software"), std::nullopt);
  EXPECT_EQ(ChooseEglDevice({kNvidia, kRadeon, kSoftware}, "1"), 1);
  EXPECT_EQ(ChooseEglDevice({kNvidia, kSoftware}, "1"), 1);  // the software device through the device platform
}

TEST(ChooseEglDevice, AnythingElseNamesTheVariableAndListsTheDevices) {
  const std::vector<EglDeviceInfo> devices = {kNvidia, kSoftware};
  const std::string listed = "(EGL lists 0: /dev/dri/card1, 1: software)";
  auto message = [&](const std::string& preference, const std::vector<EglDeviceInfo>& among) {
    try {
      ChooseEglDevice(among, preference);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(message("2", devices), "SHADERLAMPS_GL_DEVICE: there is no EGL device 2 " + listed);
  EXPECT_EQ(message("0", {}), "SHADERLAMPS_GL_DEVICE: there is no EGL device 0 (EGL lists no device)");
  for (const std::string bad : {"gpu", "-1", "1x", " 1", "1.0", "+1", "99999999999999999999", "Software"}) {
    EXPECT_EQ(message(bad, devices), "SHADERLAMPS_GL_DEVICE: '" + bad +
                                         "' is no device: expected auto, software or a device number " + listed)
        << bad;
  }
  EXPECT_EQ((EglDeviceInfo{"EGL_EXT_device_drm", ""}).Describe(), "device without a DRM file");
}

TEST(HeadlessGlContext, SoftwareGivesACoreContextOnTheCpu) {
  HeadlessGlContext context("software");
  const std::string description = context.Description();
  EXPECT_NE(description.find("4.5"), std::string::npos) << description;
  // Mesa's surfaceless platform renders with llvmpipe (or softpipe) where it is asked for software.
  EXPECT_TRUE(description.find("llvmpipe") != std::string::npos || description.find("softpipe") != std::string::npos)
      << description;
}

TEST(HeadlessGlContext, AutoGivesACoreContext) {
  HeadlessGlContext context("auto");
  EXPECT_NE(context.Description().find("4.5"), std::string::npos) << context.Description();
}

// Every device EGL lists gives a context through the device platform (the way to a GPU; on a
// machine without one, Mesa's software device).
TEST(HeadlessGlContext, EveryListedDeviceGivesACoreContext) {
  const std::vector<EglDeviceInfo> devices = ListEglDevices();
  for (size_t i = 0; i < devices.size(); ++i) {
    HeadlessGlContext context(std::to_string(i));
    EXPECT_NE(context.Description().find("4.5"), std::string::npos) << i << " " << context.Description();
    if (devices[i].IsSoftware()) {
      EXPECT_NE(context.Description().find("pipe"), std::string::npos) << i << " " << context.Description();
    }
  }
}

TEST(HeadlessGlContext, ADeviceThatIsNotThereIsAnInputError) {
  EXPECT_THROW(HeadlessGlContext("1000"), InputError);
  EXPECT_THROW(HeadlessGlContext("gpu"), InputError);
}

}  // namespace
}  // namespace shaderlamps
