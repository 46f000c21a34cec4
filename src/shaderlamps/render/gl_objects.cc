#include "shaderlamps/render/gl_objects.h"

#include <fmt/format.h>

namespace shaderlamps {

void CheckTextureStorage(GLuint texture, const char* what, int width, int height) {
  GLint immutable = GL_FALSE;
  glGetTextureParameteriv(texture, GL_TEXTURE_IMMUTABLE_FORMAT, &immutable);
  if (immutable == GL_TRUE) return;
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
  throw GlResourceError(fmt::format("the GL cannot hold a {}x{} {} (out of memory, or beyond its largest texture of {} "
                                    "per side)",
                                    width, height, what, max_size));
}

}  // namespace shaderlamps
