// A headless OpenGL 4.5 core context through EGL: Mesa's surfaceless platform on machines
// without a display or GPU (llvmpipe), a GPU's EGL driver elsewhere. The renderer itself only
// needs *a* current 4.5 context, so the live runtime can use its window's context instead.
#pragma once

#include <memory>
#include <string>

namespace shaderlamps {

// In debug builds, routes the current context's GL debug messages to the log (errors as
// errors); does nothing in release builds. The contexts here call it when they are made.
void EnableGlDebugOutput();

// "vendor | renderer | version" of the current context.
std::string CurrentGlDescription();

class HeadlessGlContext {
 public:
  // Creates the context and makes it current on this thread. Throws std::runtime_error
  // naming the failing EGL step when no context can be made.
  HeadlessGlContext();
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
