// Move-only RAII owners of OpenGL objects (4.5 direct state access). Destructors never fail:
// they delete the object if a context is current. Each wraps one GLuint name.
#pragma once

#include <stdexcept>
#include <utility>

#include "shaderlamps/render/gl.h"

namespace shaderlamps {

// The GL could not allocate storage that was asked for: out of GPU memory (llvmpipe: host
// memory), or beyond the driver's limits. Says what was asked, its size and the limit; the
// jobs add which project. Not a programmer error: the same request may fit on another GPU.
class GlResourceError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws GlResourceError unless `texture` got the storage just asked for (GL leaves a
// texture mutable, without storage, where glTextureStorage* fails: out of memory or beyond
// GL_MAX_TEXTURE_SIZE): "the GL cannot hold a <width>x<height> <what> (...)".
void CheckTextureStorage(GLuint texture, const char* what, int width, int height);

template <void (*Create)(GLuint*), void (*Delete)(GLuint)>
class GlObject {
 public:
  GlObject() { Create(&id_); }
  ~GlObject() {
    if (id_ != 0) Delete(id_);
  }
  GlObject(GlObject&& other) noexcept : id_(std::exchange(other.id_, 0)) {}
  GlObject& operator=(GlObject&& other) noexcept {
    if (this != &other) {
      if (id_ != 0) Delete(id_);
      id_ = std::exchange(other.id_, 0);
    }
    return *this;
  }
  GlObject(const GlObject&) = delete;
  GlObject& operator=(const GlObject&) = delete;
  GLuint id() const { return id_; }

 private:
  GLuint id_ = 0;
};

namespace gl_internal {
inline void CreateBuffer(GLuint* id) { glCreateBuffers(1, id); }
inline void DeleteBuffer(GLuint id) { glDeleteBuffers(1, &id); }
inline void CreateVertexArray(GLuint* id) { glCreateVertexArrays(1, id); }
inline void DeleteVertexArray(GLuint id) { glDeleteVertexArrays(1, &id); }
inline void CreateFramebuffer(GLuint* id) { glCreateFramebuffers(1, id); }
inline void DeleteFramebuffer(GLuint id) { glDeleteFramebuffers(1, &id); }
inline void CreateTexture2D(GLuint* id) { glCreateTextures(GL_TEXTURE_2D, 1, id); }
inline void CreateTexture2DArray(GLuint* id) { glCreateTextures(GL_TEXTURE_2D_ARRAY, 1, id); }
inline void CreateBufferTexture(GLuint* id) { glCreateTextures(GL_TEXTURE_BUFFER, 1, id); }
// A texture name without an object yet, as glTextureView needs it.
inline void GenTextureName(GLuint* id) { glGenTextures(1, id); }
inline void DeleteTexture(GLuint id) { glDeleteTextures(1, &id); }
inline void CreateRenderbuffer(GLuint* id) { glCreateRenderbuffers(1, id); }
inline void DeleteRenderbuffer(GLuint id) { glDeleteRenderbuffers(1, &id); }
inline void CreateSamplesQuery(GLuint* id) { glCreateQueries(GL_SAMPLES_PASSED, 1, id); }
inline void DeleteQuery(GLuint id) { glDeleteQueries(1, &id); }
inline void NoCreate(GLuint* id) { *id = 0; }
inline void DeleteProgram(GLuint id) { glDeleteProgram(id); }
}  // namespace gl_internal

using GlBuffer = GlObject<gl_internal::CreateBuffer, gl_internal::DeleteBuffer>;
using GlVertexArray = GlObject<gl_internal::CreateVertexArray, gl_internal::DeleteVertexArray>;
using GlFramebuffer = GlObject<gl_internal::CreateFramebuffer, gl_internal::DeleteFramebuffer>;
using GlTexture = GlObject<gl_internal::CreateTexture2D, gl_internal::DeleteTexture>;
using GlTextureArray = GlObject<gl_internal::CreateTexture2DArray, gl_internal::DeleteTexture>;
// A buffer's store as a 1D texel array (glTextureBuffer), which a shader reads or writes as an
// imageBuffer.
using GlBufferTexture = GlObject<gl_internal::CreateBufferTexture, gl_internal::DeleteTexture>;
// A name for glTextureView to make a view of another texture's storage (MaterialTextures).
using GlTextureView = GlObject<gl_internal::GenTextureName, gl_internal::DeleteTexture>;
using GlRenderbuffer = GlObject<gl_internal::CreateRenderbuffer, gl_internal::DeleteRenderbuffer>;
// An occlusion query: the samples that pass the depth and stencil tests between its begin and end.
using GlSamplesQuery = GlObject<gl_internal::CreateSamplesQuery, gl_internal::DeleteQuery>;

}  // namespace shaderlamps
