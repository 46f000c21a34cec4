// The renderer inside a window's context (GLFW), as the live show will run it, and what the
// window then shows, read back from the X server. Run under Xvfb (ctest runs this binary
// through xvfb-run); without a display the tests fail with GlWindow's error.
#include "shaderlamps/render/gl_window.h"

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include <gtest/gtest.h>

#include "shaderlamps/geometry/builtin_objects.h"
#include "shaderlamps/image/color.h"
#include "shaderlamps/render/gl_context.h"
#include "shaderlamps/render/renderer.h"
#include "shaderlamps/render/x11_readback_for_tests.h"
#include "shaderlamps/scene/project.h"
#include "shaderlamps/shading/appearance.h"

namespace shaderlamps {
namespace {

// The vase project's first projector at 160 x 120 and the frame the renderer encodes for it
// in whatever context is current.
struct VaseFrame {
  Project project = ReadProject(SL_SOURCE_DIR "/examples/vase_2proj.json");
  std::vector<TriangleMesh> meshes{MakeVase()};
  PinholeCamera camera;
  Rigid3d pose;

  VaseFrame() {
    Projector projector = project.projectors[0];
    projector.Resize(160);
    camera = *projector.intrinsics;
    pose = *projector.proj_from_world;
  }

  Image16 Render() const {
    const ResolvedAppearance appearance = ResolveAppearance(project, {meshes[0].material_names});
    ProjectorRenderer renderer(meshes, {0.8}, appearance);
    FrameOptions options;
    options.viewer_position = project.viewers[0].position;
    options.response = project.projectors[0].response;
    return renderer.RenderEncodedFrame(camera, pose, options, 2.0);
  }
};

TEST(GlWindow, TheRendererDrawsTheSameFrameInAWindowsContext) {
  const VaseFrame vase;
  Image16 headless;
  {
    HeadlessGlContext context;
    headless = vase.Render();
  }
  GlWindowOptions options;
  options.width = vase.camera.width;
  options.height = vase.camera.height;
  options.vsync = false;
  GlWindow window(options);
  std::printf("window context: %s\n", window.Description().c_str());
  ASSERT_EQ(window.width(), vase.camera.width);
  ASSERT_EQ(window.height(), vase.camera.height);
  const Image16 windowed = vase.Render();
  ASSERT_TRUE(windowed.SameShape(headless));
  size_t lit = 0;
  for (size_t i = 0; i < headless.values().size(); ++i) lit += headless.values()[i] > 0;
  EXPECT_GT(lit, headless.values().size() / 20) << "the vase is in the frame";
  EXPECT_EQ(windowed.values(), headless.values()) << "the same GL calls and shaders in another context";
}

TEST(GlWindow, PresentShowsTheFramePixelForPixel) {
  const VaseFrame vase;
  GlWindowOptions options;
  options.width = vase.camera.width;
  options.height = vase.camera.height;
  options.vsync = false;
  GlWindow window(options);
  const Image16 frame = vase.Render();
  // Twice: the first frame shown may still be the window being mapped.
  window.Present(frame);
  window.PollEventsAndShouldClose();
  window.Present(frame);
  window.PollEventsAndShouldClose();

  // What the X server holds for the window, pixel by pixel.
  ASSERT_NE(window.NativeDisplay(), nullptr) << "an X11 display (run under Xvfb)";
  const Image8 shown = ReadX11Window(window.NativeDisplay(), window.NativeWindow(), window.width(), window.height());
  const Image8 expected = RoundTo8Bit(frame);  // the 8-bit framebuffer's nearest levels
  size_t off = 0, worst = 0;
  for (size_t i = 0; i < shown.values().size(); ++i) {
    const size_t d = static_cast<size_t>(std::abs(int(shown.values()[i]) - int(expected.values()[i])));
    worst = std::max(worst, d);
    off += d > 1;
  }
  std::printf("shown vs frame: worst %zu of 255, %zu values more than 1 off\n", worst, off);
  // GL converts 16 to 8 bits by rounding (GL 4.5 §2.3.5.2); 1 allows an implementation that
  // truncates. A frame turned over, shifted or scaled would be far off.
  EXPECT_LE(worst, 1u);
  EXPECT_EQ(off, 0u);
}

TEST(GlWindow, NoSuchMonitorIsNamed) {
  GlWindowOptions options;
  options.monitor = 99;
  try {
    GlWindow window(options);
    ADD_FAILURE() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()).rfind("window: no monitor 99 (the display has ", 0), 0u) << e.what();
  }
}

}  // namespace
}  // namespace shaderlamps
