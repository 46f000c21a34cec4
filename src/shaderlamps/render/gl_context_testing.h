// For the render module's tests: one headless GL context for the whole test program, made
// current by each call.
#pragma once

#include "shaderlamps/render/gl_context.h"

namespace shaderlamps {

inline HeadlessGlContext& TestGlContext() {
  static HeadlessGlContext context;
  context.MakeCurrent();
  return context;
}

}  // namespace shaderlamps
