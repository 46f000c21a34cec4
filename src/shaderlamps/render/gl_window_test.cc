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

// One of the vase project's projectors at 160 x 120 and the frame the renderer encodes for
// it in whatever context is current.
struct VaseFrame {
  Project project = ReadProject(SL_SOURCE_DIR "/examples/vase_2proj.json");
  std::vector<TriangleMesh> meshes{MakeVase()};
  int index;
  PinholeCamera camera;
  Rigid3d pose;

  explicit VaseFrame(int projector_index = 0) : index(projector_index) {
    Projector projector = project.projectors[projector_index];
    projector.Resize(160);
    camera = *projector.intrinsics;
    pose = *projector.proj_from_world;
  }

  Image16 Render() const {
    const ResolvedAppearance appearance = ResolveAppearance(project, {meshes[0].material_names});
    ProjectorRenderer renderer(meshes, {0.8}, appearance);
    FrameOptions options;
    options.viewer_position = project.viewers[0].position;
    options.response = project.projectors[index].response;
    return renderer.RenderEncodedFrame(camera, pose, options, 2.0);
  }

  GlWindowOptions WindowOptions() const {
    GlWindowOptions options;
    options.width = camera.width;
    options.height = camera.height;
    options.vsync = false;
    return options;
  }
};

TEST(GlWindow, TheRendererDrawsTheSameFrameInAWindowsContext) {
  const VaseFrame vase;
  Image16 headless;
  {
    HeadlessGlContext context;
    headless = vase.Render();
  }
  GlWindow window(vase.WindowOptions());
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

// Largest difference between what the X server shows for a window and 8-bit values.
int LargestDifferenceShown(const GlWindow& window, const Image8& expected) {
  const Image8 shown = ReadX11Window(window.NativeDisplay(), window.NativeWindow(), window.width(), window.height());
  int worst = 0;
  for (size_t i = 0; i < shown.values().size(); ++i) {
    worst = std::max(worst, std::abs(int(shown.values()[i]) - int(expected.values()[i])));
  }
  return worst;
}

// Shows the frame (twice: the first may still meet the window being mapped).
void Show(GlWindow& window, const Image16& frame) {
  for (int i = 0; i < 2; ++i) {
    window.Present(frame);
    window.PollEventsAndShouldClose();
  }
}

TEST(GlWindow, PresentShowsTheFramePixelForPixel) {
  const VaseFrame vase;
  for (const bool dither : {false, true}) {
    GlWindowOptions options = vase.WindowOptions();
    options.dither = dither;
    GlWindow window(options);
    ASSERT_NE(window.NativeDisplay(), nullptr) << "an X11 display (run under Xvfb)";
    const Image16 frame = vase.Render();
    Show(window, frame);
    // What the X server holds for the window, pixel by pixel: with dithering exactly
    // DitherTo8Bit's values; without, GL's conversion to 8 bits, round(v / 257) by GL 4.5
    // §2.3.5.2 (1 allows an implementation that truncates). A frame turned over, shifted or
    // scaled would be far off.
    const int off_dithered = LargestDifferenceShown(window, DitherTo8Bit(frame));
    const int off_rounded = LargestDifferenceShown(window, RoundTo8Bit(frame));
    std::printf("dither %d: shown vs DitherTo8Bit worst %d, vs RoundTo8Bit worst %d (of 255)\n", int(dither),
                off_dithered, off_rounded);
    if (dither) {
      EXPECT_EQ(off_dithered, 0);
    } else {
      EXPECT_LE(off_rounded, 1);
    }
  }
}

TEST(GlWindow, TwoWindowsAtOnceEachShowTheirProjectorsFrame) {
  // A live show with one window per projector output, each with its own context and renderer.
  const VaseFrame left(0), right(1);
  GlWindowOptions left_options = left.WindowOptions(), right_options = right.WindowOptions();
  left_options.x = left_options.y = 0;
  right_options.x = left_options.width + 20;  // side by side on the 640 x 480 screen
  right_options.y = 0;
  GlWindow left_window(left_options), right_window(right_options);
  left_window.MakeCurrent();
  const Image16 left_frame = left.Render();
  right_window.MakeCurrent();
  const Image16 right_frame = right.Render();
  ASSERT_NE(left_frame.values(), right_frame.values());
  Show(left_window, left_frame);
  Show(right_window, right_frame);
  EXPECT_EQ(LargestDifferenceShown(left_window, DitherTo8Bit(left_frame)), 0);
  EXPECT_EQ(LargestDifferenceShown(right_window, DitherTo8Bit(right_frame)), 0);
  EXPECT_GT(LargestDifferenceShown(right_window, DitherTo8Bit(left_frame)), 16) << "the windows show different frames";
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
