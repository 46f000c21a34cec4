#include "shaderlamps/render/renderer.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <memory>
#include <numeric>
#include <optional>
#include <tuple>
#include <utility>

#include <fmt/format.h>

#include "shaderlamps/core/check.h"
#include "shaderlamps/geometry/mesh_repair.h"
#include "shaderlamps/geometry/ray_caster.h"
#include "shaderlamps/render/gl.h"
#include "shaderlamps/render/gl_objects.h"
#include "shaderlamps/render/material_textures.h"
#include "shaderlamps/render/program_variants.h"
#include "shaderlamps/render/projector_view.h"
#include "shaderlamps/render/shader.h"
#include "shaderlamps/shading/shading.h"

namespace shaderlamps {
namespace {

Eigen::Matrix4f ToFloat(const Mat4d& m) { return m.cast<float>(); }

void SetMatrix(const GlProgram& program, const std::string& name, const Mat4d& m) {
  const Eigen::Matrix4f f = ToFloat(m);
  glProgramUniformMatrix4fv(program.id(), program.Location(name), 1, GL_FALSE, f.data());  // column-major
}
void SetVec3(const GlProgram& program, const std::string& name, const Vec3d& v) {
  glProgramUniform3f(program.id(), program.Location(name), float(v.x()), float(v.y()), float(v.z()));
}
void SetFloat(const GlProgram& program, const std::string& name, double v) {
  glProgramUniform1f(program.id(), program.Location(name), float(v));
}
void SetInt(const GlProgram& program, const std::string& name, int v) {
  glProgramUniform1i(program.id(), program.Location(name), v);
}

// How an image's rows map to a texture's: kBottomFirst puts the image's bottom row at GL's
// t = 0 (one upload call per row, as GL has no negative row stride); kTopFirst keeps the
// image's row order, row y at texel row y, in one call (the shader then flips the row it
// reads: for a 1024x768 weight image, one call per row cost about 1 ms a frame on llvmpipe).
enum class RowOrder { kBottomFirst, kTopFirst };

// Allocates a depth (or depth and stencil) renderbuffer's storage, GlResourceError where the
// GL cannot.
void RenderbufferDepthStorage(const GlRenderbuffer& depth, int width, int height,
                              GLenum format = GL_DEPTH_COMPONENT32F) {
  glNamedRenderbufferStorage(depth.id(), format, width, height);
  GLint got_width = 0;
  glGetNamedRenderbufferParameteriv(depth.id(), GL_RENDERBUFFER_WIDTH, &got_width);
  if (got_width == width) return;
  GLint max_size = 0;
  glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  throw GlResourceError(fmt::format("the GL cannot hold a {}x{} depth buffer (out of memory, or beyond its largest of {} "
                                    "per side)",
                                    width, height, max_size));
}

// Replaces the contents of a texture of the image's size.
void UploadInto(const ImageF& image, const GlTexture& texture, RowOrder order = RowOrder::kBottomFirst) {
  const int channels = image.channels();
  const GLenum format = channels == 1 ? GL_RED : channels == 2 ? GL_RG : channels == 3 ? GL_RGB : GL_RGBA;
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (order == RowOrder::kTopFirst) {
    glTextureSubImage2D(texture.id(), 0, 0, 0, image.width(), image.height(), format, GL_FLOAT, image.data());
    return;
  }
  for (int y = 0; y < image.height(); ++y) {
    glTextureSubImage2D(texture.id(), 0, 0, image.height() - 1 - y, image.width(), 1, format, GL_FLOAT, image.row(y));
  }
}

// Uploads an image as a new texture (see UploadInto).
GlTexture UploadTexture(const ImageF& image, GLenum internal_format, bool linear_filter, bool repeat,
                        RowOrder order = RowOrder::kBottomFirst) {
  GlTexture texture;
  glTextureStorage2D(texture.id(), 1, internal_format, image.width(), image.height());
  CheckTextureStorage(texture.id(), "texture", image.width(), image.height());
  UploadInto(image, texture, order);
  const GLint filter = linear_filter ? GL_LINEAR : GL_NEAREST;
  glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, filter);
  glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, filter);
  const GLint wrap = repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, wrap);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, wrap);
  return texture;
}

// The response's LUT as a lut_size x 1 RGB texture.
GlTexture UploadResponseLut(const ProjectorResponse& response) {
  ImageF table(static_cast<int>(response.lut.size()), 1, 3);
  for (size_t i = 0; i < response.lut.size(); ++i) {
    for (int c = 0; c < 3; ++c) table.at(static_cast<int>(i), 0, c) = static_cast<float>(response.lut[i][c]);
  }
  return UploadTexture(table, GL_RGB32F, false, false);
}

// Sets the uniforms of response.glsl in `program` (a variant with RESPONSE_LUT equal to
// !response.lut.empty()), the LUT on texture unit `unit`.
void SetResponse(const GlProgram& program, const ProjectorResponse& response, GLuint unit) {
  SetFloat(program, "inverse_gamma", 1.0 / response.gamma);
  SetFloat(program, "black_level", response.black_level);
  SetFloat(program, "inverse_black_range", 1.0 / (1.0 - response.black_level));
  SetInt(program, "lut_size", static_cast<int>(response.lut.size()));
  SetInt(program, "lut", static_cast<int>(unit));
}

GlTexture MakeTarget(GLenum internal_format, int width, int height) {
  GlTexture texture;
  glTextureStorage2D(texture.id(), 1, internal_format, width, height);
  CheckTextureStorage(texture.id(), "render target", width, height);
  glTextureParameteri(texture.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(texture.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTextureParameteri(texture.id(), GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return texture;
}

// Reads a 4-channel texture back with row 0 = top, the first `channels` of each pixel: the
// one place images are flipped from GL's order. `format` and `type` are the texture's own
// layout (GL_RGBA or GL_RGBA_INTEGER and the texel type), so the driver copies without
// converting: a conversion (such as dropping alpha) costs Mesa a temporary of the whole
// image, which on a CPU driver took more time than drawing the frame. Fewer than 4 channels
// go through `staging`, kept by the caller from call to call. `image` keeps its storage when
// it has the size.
template <typename T>
void ReadTexture(const GlTexture& texture, int width, int height, int channels, GLenum format, GLenum type,
                 std::vector<T>* staging, Image<T>* image_out) {
  Image<T>& image = *image_out;
  if (image.width() != width || image.height() != height || image.channels() != channels) {
    image = Image<T>(width, height, channels);
  }
  const size_t row = size_t(width) * 4;
  T* rgba = image.data();
  if (channels != 4) {
    staging->resize(row * height);
    rgba = staging->data();
  }
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glGetTextureImage(texture.id(), 0, format, type, static_cast<GLsizei>(row * height * sizeof(T)), rgba);
  if (channels == 4) {
    for (int y = 0; y < height / 2; ++y) std::swap_ranges(image.row(y), image.row(y) + row, image.row(height - 1 - y));
    return;
  }
  for (int y = 0; y < height; ++y) {
    const T* from = rgba + (height - 1 - y) * row;
    T* to = image.row(y);
    for (int x = 0; x < width; ++x) {
      for (int c = 0; c < channels; ++c) to[x * channels + c] = from[4 * x + c];
    }
  }
}

// The stencil reference of the frame's shading pass for theta_max: the pixels whose stencil
// value (gbuffer.frag's level of cos theta_p) is at least this one may be lit, the others
// are not. gbuffer.frag says why floor(kCosLevels cos theta_max) + 1 is low enough; at least
// 1, which leaves out the back faces (0).
int StencilReferenceOf(double theta_max_deg) {
  const double levels = std::floor(kCosLevels * std::cos(theta_max_deg * M_PI / 180.0)) + 1;
  return static_cast<int>(std::clamp(levels, 1.0, 255.0));
}

// A colour texture of one format, with a depth buffer where the pass drawing into it tests
// depth itself (the bare render; the frame passes draw with their geometry buffer's depth).
struct RenderTarget {
  GlTexture color;
  std::optional<GlRenderbuffer> depth;
  GlFramebuffer framebuffer;
  RenderTarget(GLenum format, int w, int h, bool with_depth) : color(MakeTarget(format, w, h)) {
    glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, color.id(), 0);
    if (with_depth) {
      depth.emplace();
      RenderbufferDepthStorage(*depth, w, h);
      glNamedFramebufferRenderbuffer(framebuffer.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth->id());
    }
  }
  // Colour to zero, depth to far.
  void Clear() {
    const float zero[4] = {0, 0, 0, 0};
    const float one = 1.0f;
    glClearNamedFramebufferfv(framebuffer.id(), GL_COLOR, 0, zero);
    if (depth) glClearNamedFramebufferfv(framebuffer.id(), GL_DEPTH, 0, &one);
  }
};

// The material table is one texel row per kind of value, a column per slot: GL 4.5 holds
// textures 16384 texels wide on every driver.
constexpr int kMaxMaterialSlots = 16384;

struct GpuGroup {
  int material_id;
  GLsizei first_index;
  GLsizei count;
  int first_triangle;
};

struct GpuMesh {
  GlVertexArray vao;
  GlBuffer vertices, indices;
  std::vector<GpuGroup> groups;
  std::vector<int> original_triangle;  // sorted index -> mesh triangle index
  Box3d bounds;
  // geometry's IsClosedAndOutward: back faces may be culled from outside the solid, which
  // `solid` (a ray caster of the mesh alone, made from `solid_mesh`'s positions and triangles
  // the first time an eye is inside the bounds) tells for an eye inside the bounds.
  bool closed_outward = false;
  TriangleMesh solid_mesh;
  std::unique_ptr<RayCaster> solid;

  bool IsOutside(const Vec3d& eye) {
    if (!bounds.contains(eye)) return true;
    if (!solid) {
      solid = std::make_unique<RayCaster>();
      solid->AddMesh(solid_mesh);
      solid->Commit();
    }
    return IsOutsideSolids(*solid, eye);
  }
};

// The wall times of the passes (RendererOptions::time_passes, where `timed`): Begin waits for
// the work before a pass (glFinish) and starts the clock, End(&PassTimes::x) waits for the
// pass and records its time as x. Passes never nest, so one clock serves them all. The
// shading pass's also counts the samples it shades (Begin(true): PassTimes::shaded_pixels).
class PassClock {
 public:
  bool timed = false;
  PassTimes times;  // the latest of each kind of pass (0: not drawn)
  void Begin(bool count_samples = false) {
    if (!timed) return;
    glFinish();
    counting_ = count_samples;
    if (counting_) glBeginQuery(GL_SAMPLES_PASSED, samples_.id());
    start_ = std::chrono::steady_clock::now();
  }
  // `adding`: to the pass's time so far this frame (a frame that clears two targets).
  void End(double PassTimes::*pass, bool adding = false) {
    if (!timed) return;
    if (counting_) glEndQuery(GL_SAMPLES_PASSED);
    glFinish();
    const double ms = 1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    times.*pass = adding ? times.*pass + ms : ms;
    if (counting_) glGetQueryObjecti64v(samples_.id(), GL_QUERY_RESULT, &times.shaded_pixels);
    counting_ = false;
  }
  // A new frame (each public frame function starts one, before clearing its targets): its
  // passes not drawn until they are.
  void StartFrame() {
    times.geometry_ms = times.shading_ms = times.encoding_ms = times.clear_ms = 0;
    times.shaded_pixels = 0;
  }

 private:
  std::chrono::steady_clock::time_point start_;
  GlSamplesQuery samples_;
  bool counting_ = false;
};

struct ShadowMap {
  // The depth of one view (`depth`) or of a cube map's six faces (`cube_depth`'s layers:
  // face 2 a + (0 for +axis a, 1 for -axis a), as CubeFaceViewFromWorld orients them).
  GlTexture depth;
  GlTextureArray cube_depth;
  GlFramebuffer framebuffer;  // the depth texture (its layer, for a cube map) drawn into
  // The light the map was last drawn for (its type, position, direction and outer cone are
  // what the map depends on); none before the map is made.
  std::optional<VirtualLight> drawn_for;
  GLenum depth_format = 0;  // `depth`'s storage format (kOneViewShadowDepthFormat or a spot's); 0: none yet
  bool cube_depth_made = false;  // its storage allocated
  std::vector<Mat4d> clip_from_world;  // one per face
  int faces_drawn = 0;  // of them holding the scene's depth (a spot's cube map skips faces outside its cone)
  int size = 0;            // texels per side; 0 for a light without shadows
  // The normal offset per unit of clip w (kShadowNormalOffsetTexels texels at w = 1): a
  // point light's texels, and so its offset, grow with the depth along its view.
  double normal_offset_per_w = 0;
  // A cube map's: each face's tan(half field of view), a little over 1 (the guard band), and
  // its window depth as depth_a + depth_b / (distance along the face's axis).
  double face_tan = 1, depth_a = 0, depth_b = 0;
  bool cube() const { return clip_from_world.size() == 6; }
};

// The frame's geometry pass outputs (gbuffer.frag) with their depth, and the framebuffers
// of the two passes: `geometry` draws the outputs and the depth; `shade` has the depth
// (tested, not written) and the frame's colour as output 0, attached per frame.
struct GeometryBuffer {
  GlTexture surface;  // RGBA32UI, packed as gbuffer.frag says
  // The depth (32-bit float, as the bare render's and the coverage pass's) with the stencil
  // values gbuffer.frag writes where it writes them (COS_LEVELS).
  GlRenderbuffer depth;
  GlFramebuffer geometry, shade;
  GeometryBuffer(int w, int h) : surface(MakeTarget(GL_RGBA32UI, w, h)) {
    RenderbufferDepthStorage(depth, w, h, GL_DEPTH32F_STENCIL8);
    glNamedFramebufferTexture(geometry.id(), GL_COLOR_ATTACHMENT0, surface.id(), 0);
    glNamedFramebufferRenderbuffer(geometry.id(), GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth.id());
    glNamedFramebufferRenderbuffer(shade.id(), GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, depth.id());
  }
};

// A weight image on the GPU (R32F, rows top first) with a copy of what it holds, uploaded
// again only where a frame's weights differ from it bit for bit.
struct KeptWeights {
  ImageF image;
  GlTexture texture;
  const GlTexture& Holding(const ImageF& weights) {
    if (image.width() != weights.width() || image.height() != weights.height()) {
      texture = UploadTexture(weights, GL_R32F, false, false, RowOrder::kTopFirst);
      image = weights;
    } else if (std::memcmp(image.data(), weights.data(), weights.values().size() * sizeof(float)) != 0) {
      UploadInto(weights, texture, RowOrder::kTopFirst);
      image = weights;
    }
    return texture;
  }
};

// The view-independent part of one projector view's frame (frame.frag's a and S) with the
// geometry pass of its view, kept while what it depends on is unchanged: the view (camera
// and pose), theta_max and where the lights are (SetLights; a light that moved makes only its
// own S stale). With it the weights its frames were last drawn with, uploaded again when they
// change.
struct FramePart {
  PinholeCamera camera;
  Mat34d proj_from_world = Mat34d::Zero();
  double theta_max_deg = 0;
  bool valid = false;
  unsigned stale_lights = 0;  // bit i: light i's S is for where the light was (a and the others' hold)
  uint64_t last_use = 0;

  GeometryBuffer geometry;
  bool geometry_drawn = false;  // the view's geometry pass, valid for the part's life once drawn
  // Its surface texels hold every pixel's base colour (frame.frag's RESOLVE_SURFACE, written by
  // the part's first frame), deferred textures sampled: later frames sample none.
  bool surface_resolved = false;
  GlTexture lights_0, lights_1;  // RGBA32F: a, S_0, S_1, S_2; R32F: S_3 (made for four lights)
  bool has_lights_1 = false;
  bool writes_lights_1 = false;  // the renderer has four lights
  GlFramebuffer write;           // output colour + parts + the geometry's surface and depth
  KeptWeights weights;           // the weights of the view's last frame

  FramePart(const PinholeCamera& view_camera, const Rigid3d& view_pose, int num_lights)
      : camera(view_camera), proj_from_world(view_pose.ToMatrix3x4()), geometry(camera.width, camera.height) {
    lights_0 = MakeTarget(GL_RGBA32F, camera.width, camera.height);
    glNamedFramebufferTexture(write.id(), GL_COLOR_ATTACHMENT1, lights_0.id(), 0);
    glNamedFramebufferTexture(write.id(), GL_COLOR_ATTACHMENT3, geometry.surface.id(), 0);
    glNamedFramebufferRenderbuffer(write.id(), GL_DEPTH_STENCIL_ATTACHMENT, GL_RENDERBUFFER, geometry.depth.id());
    SetNumLights(num_lights);
  }
  // For the renderer's (new) lights: a and S to be shaded anew, with the textures they need.
  void SetNumLights(int num_lights) {
    valid = false;
    stale_lights = 0;
    if (num_lights > 3 && !has_lights_1) {
      lights_1 = MakeTarget(GL_R32F, camera.width, camera.height);
      has_lights_1 = true;
      glNamedFramebufferTexture(write.id(), GL_COLOR_ATTACHMENT2, lights_1.id(), 0);
    }
    writes_lights_1 = num_lights > 3;
    DrawTo(false);
  }
  // The write framebuffer's outputs: the frame, the parts, and the resolved surface or not.
  void DrawTo(bool resolving_surface) {
    const GLenum buffers[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1,
                               writes_lights_1 ? GLenum{GL_COLOR_ATTACHMENT2} : GLenum{GL_NONE},
                               resolving_surface ? GLenum{GL_COLOR_ATTACHMENT3} : GLenum{GL_NONE}};
    glNamedFramebufferDrawBuffers(write.id(), 4, buffers);
  }
  bool IsOf(const PinholeCamera& view_camera, const Rigid3d& view_pose) const {
    return camera == view_camera && proj_from_world == view_pose.ToMatrix3x4();
  }
  // Whether the kept part is this frame's, but for the S of its stale lights.
  bool Holds(const FrameOptions& options) const { return valid && theta_max_deg == options.theta_max_deg; }
  // Records what the part is about to be drawn for.
  void Keep(const FrameOptions& options) {
    theta_max_deg = options.theta_max_deg;
    valid = true;
  }
};

}  // namespace

struct ProjectorRenderer::Impl {
  std::vector<GpuMesh> meshes;
  std::vector<std::vector<const ResolvedMaterial*>> materials;
  std::optional<MaterialTextures> textures;
  ResolvedAppearance appearance;
  Box3d bounds;
  GlProgram coverage = CompileProgram(CoverageProgramVariant());
  GlProgram depth = CompileProgram(ShadowDepthProgramVariant());
  GlVertexArray empty_vao;
  std::vector<ShadowMap> shadow_maps;  // one per light (size 0 if no shadows)
  int shadow_map_size = 0;             // RendererOptions'
  ShadowFilter shadow_filter = ShadowFilter::kTent;  // RendererOptions'

  // Every (mesh, material) pair has a slot, a column of the material table (frame.frag's
  // header says its rows): slot_base[m] + material id.
  std::vector<int> slot_base;
  GlTexture material_table;
  bool any_specular = false;

  // The albedo, geometry, frame and encoding programs come in variants specialised at
  // compile time (program_variants.h), compiled on first use and kept: the lights' are the
  // renderer's, the rest are chosen per material group and frame.
  LightSetVariant light_set;
  std::map<std::pair<std::string, ShaderDefines>, GlProgram> variants;
  const GlProgram& Variant(const ProgramVariant& variant) {
    auto key = std::make_pair(variant.fragment_files.back(), variant.defines);
    auto it = variants.find(key);
    if (it == variants.end()) it = variants.emplace(key, CompileProgram(variant)).first;
    return it->second;
  }
  bool HasTexture(size_t m, int material_id) const { return materials[m][material_id]->texture != nullptr; }
  const GlProgram& AlbedoProgram(size_t m, int material_id) {
    return Variant(AlbedoProgramVariant(HasTexture(m, material_id)));
  }
  // The geometry pass writes each pixel's level of cos theta_p as its stencil value
  // (RendererOptions::skip_unlit_pixels, where the GL can).
  bool cos_levels = false;
  const GlProgram& GeometryProgram(size_t m, int material_id) {
    return Variant(
        GeometryProgramVariant(HasTexture(m, material_id), textures->Of(m, material_id).deferred, cos_levels));
  }
  // `surface_resolved`: the geometry pass's surface texels hold base colours everywhere (a kept
  // part's after its first frame); `resolve_surface`: the frame writes them so (mode 1);
  // `stencil_leaves_unlit`: the stencil test leaves out the unlit pixels.
  const GlProgram& FrameProgram(bool weights, bool encode, bool lut, int part_mode, unsigned stale_lights,
                                bool surface_resolved, bool resolve_surface, bool stencil_leaves_unlit,
                                bool output_buffer) {
    return Variant(FrameProgramVariant(light_set, any_specular, weights, encode, lut, part_mode, stale_lights,
                                       surface_resolved ? 0 : textures->num_deferred_groups(), resolve_surface,
                                       stencil_leaves_unlit, output_buffer));
  }
  const GlProgram& EncodeProgram(bool remap, bool lut, bool output_buffer) {
    return Variant(EncodeProgramVariant(remap, lut, output_buffer));
  }

  // GL objects kept from frame to frame (a live show renders the same projectors every
  // frame; creating and freeing them per frame costs more than drawing on a CPU driver):
  // render targets by format and size (RGBA32F linear frames, RGBA16 drive values), the
  // weights of the last frame without a kept part (a kept part has its own), the lens
  // pre-distortion map of the last distorted camera, the last response LUT.
  std::map<std::tuple<GLenum, int, int, bool>, RenderTarget> targets;
  // The kept target of this format and size, with or without a depth buffer.
  RenderTarget& Target(GLenum format, int w, int h, bool with_depth = false) {
    return targets.try_emplace({format, w, h, with_depth}, format, w, h, with_depth).first->second;
  }
  // The same, cleared (for a pass that does not write every pixel).
  RenderTarget& ClearedTarget(GLenum format, int w, int h, bool with_depth = false) {
    RenderTarget& target = Target(format, w, h, with_depth);
    pass_clock.Begin();
    target.Clear();
    pass_clock.End(&PassTimes::clear_ms, /*adding=*/true);
    return target;
  }
  // The geometry buffers of frames drawn without a kept part, by size.
  std::map<std::pair<int, int>, GeometryBuffer> geometry_buffers;
  GeometryBuffer& ScratchGeometryBuffer(int w, int h) { return geometry_buffers.try_emplace({w, h}, w, h).first->second; }
  KeptWeights weights;
  GlTexture remap;
  std::optional<PinholeCamera> remap_camera;
  // The last response LUT, uploaded again only when it changes.
  std::vector<std::array<double, 3>> lut_values;
  GlTexture lut;
  // Binds the response's LUT (none for a gamma response) to texture unit `unit`.
  void BindResponseLut(const ProjectorResponse& response, GLuint unit) {
    if (!response.lut.empty() && response.lut != lut_values) {
      lut = UploadResponseLut(response);
      lut_values = response.lut;
    }
    glBindTextureUnit(unit, response.lut.empty() ? 0 : lut.id());
  }
  // Read-back buffers of ReadTexture, kept from frame to frame.
  std::vector<float> staging_float;
  std::vector<uint16_t> staging_16;
  // The drive values of the last encoded frame written to a buffer
  // (RendererOptions::write_frames_to_buffer), as response.glsl's frame_values: made again
  // for a frame of another size.
  struct FrameValues {
    GlBuffer buffer;
    GlBufferTexture texture;
    int width = 0, height = 0;
    // Three per pixel.
    static size_t ValuesOf(int width, int height) { return static_cast<size_t>(width) * static_cast<size_t>(height) * 3; }
    size_t values() const { return ValuesOf(width, height); }
  };
  std::optional<FrameValues> frame_values;
  bool write_frames_to_buffer = true;
  GLint max_buffer_texels = 0;  // GL_MAX_TEXTURE_BUFFER_SIZE
  // A framebuffer without attachments, for the encoding pass storing into frame_values.
  GlFramebuffer no_attachments;
  // The buffer for the drive values of a `width` x `height` frame (3 16-bit values per
  // pixel), cleared to 0 where `clear` (the shading pass stores only the pixels it shades; the
  // encoding pass stores every pixel), bound to image unit 0 for response.glsl's
  // frame_values; none where the GL's texel buffers hold fewer values.
  const FrameValues* FrameValuesFor(int width, int height, bool clear) {
    const size_t values = FrameValues::ValuesOf(width, height);
    if (!write_frames_to_buffer || values > static_cast<size_t>(max_buffer_texels)) return nullptr;
    if (!frame_values || frame_values->width != width || frame_values->height != height) {
      frame_values.reset();
      frame_values.emplace();
      const GLsizeiptr bytes = static_cast<GLsizeiptr>(values * sizeof(uint16_t));
      glNamedBufferStorage(frame_values->buffer.id(), bytes, nullptr, GL_DYNAMIC_STORAGE_BIT);
      GLint64 size = 0;
      glGetNamedBufferParameteri64v(frame_values->buffer.id(), GL_BUFFER_SIZE, &size);
      if (size != bytes) {
        frame_values.reset();
        return nullptr;  // out of memory: the frame goes through a texture, which says so where it fails too
      }
      glTextureBuffer(frame_values->texture.id(), GL_R16, frame_values->buffer.id());
      frame_values->width = width;
      frame_values->height = height;
    }
    if (clear) {
      // Zero bytes: llvmpipe clears a buffer with a 1-byte value by memset.
      const uint8_t zero = 0;
      pass_clock.Begin();
      glClearNamedBufferData(frame_values->buffer.id(), GL_R8, GL_RED, GL_UNSIGNED_BYTE, &zero);
      pass_clock.End(&PassTimes::clear_ms, /*adding=*/true);
    }
    glBindImageTexture(0, frame_values->texture.id(), 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R16);
    return &*frame_values;
  }
  // Reads `buffer` back into `frame` (made the buffer's size where it is not) once a pass has
  // stored the frame's drive values, and unbinds it.
  void ReadFrameValues(const FrameValues& buffer, Image16* frame) {
    glBindImageTexture(0, 0, 0, GL_FALSE, 0, GL_WRITE_ONLY, GL_R16);
    glMemoryBarrier(GL_BUFFER_UPDATE_BARRIER_BIT);  // the shader's stores made visible to the read back
    if (frame->width() != buffer.width || frame->height() != buffer.height || frame->channels() != 3) {
      *frame = Image16(buffer.width, buffer.height, 3);
    }
    glGetNamedBufferSubData(buffer.buffer.id(), 0, static_cast<GLsizeiptr>(buffer.values() * sizeof(uint16_t)),
                            frame->data());
  }
  // The frame parts of the last RendererOptions::cached_views projector views.
  int max_frame_parts = 0;
  std::vector<std::unique_ptr<FramePart>> frame_parts;
  uint64_t frame_count = 0;
  bool last_frame_reused_part = false;
  unsigned last_frame_shaded_lights = 0;
  PassClock pass_clock;  // RendererOptions::time_passes
  // The kept part of this view, or a new one (replacing the least recently used).
  FramePart& FramePartOf(const PinholeCamera& camera, const Rigid3d& proj_from_world) {
    ++frame_count;
    FramePart* part = nullptr;
    for (auto& p : frame_parts) {
      if (p->IsOf(camera, proj_from_world)) part = p.get();
    }
    if (part == nullptr) {
      auto fresh = std::make_unique<FramePart>(camera, proj_from_world, static_cast<int>(shadow_maps.size()));
      if (static_cast<int>(frame_parts.size()) < max_frame_parts) {
        frame_parts.push_back(std::move(fresh));
        part = frame_parts.back().get();
      } else {
        auto oldest = std::min_element(frame_parts.begin(), frame_parts.end(),
                                       [](const auto& a, const auto& b) { return a->last_use < b->last_use; });
        *oldest = std::move(fresh);
        part = oldest->get();
      }
    }
    part->last_use = frame_count;
    return *part;
  }

  // Draws every group, `per_group(mesh, group)` setting the uniforms before each draw, for a
  // depth-tested pass that keeps only the nearest surfaces (the coverage pass, the frame's
  // geometry pass, the bare render, shadow maps), seen from `eye` (none: a directional light's
  // view, from outside everything): a closed, outward mesh is drawn with its back faces
  // culled where the eye is outside its solid (outside its bounds, or IsOutsideSolids). From
  // outside such a solid the first surface along a ray faces the eye, so the pass keeps what
  // it kept without culling, for about half the triangles.
  template <typename F>
  void DrawNearestSurfaces(const std::optional<Vec3d>& eye, F&& per_group) {
    glCullFace(GL_BACK);
    for (size_t m = 0; m < meshes.size(); ++m) {
      const bool cull = meshes[m].closed_outward && (!eye || meshes[m].IsOutside(*eye));
      if (cull) glEnable(GL_CULL_FACE);
      DrawMesh(m, per_group);
      if (cull) glDisable(GL_CULL_FACE);
    }
    glBindVertexArray(0);
  }

  template <typename F>
  void DrawMesh(size_t m, F& per_group) {
    glBindVertexArray(meshes[m].vao.id());
    for (const GpuGroup& g : meshes[m].groups) {
      per_group(m, g);
      glDrawElements(GL_TRIANGLES, g.count, GL_UNSIGNED_INT,
                     reinterpret_cast<const void*>(static_cast<uintptr_t>(g.first_index) * sizeof(uint32_t)));
    }
  }

  // A material group's base colour (the other material values are the material table's), for
  // the passes that sample it (the bare render; the geometry pass but for a deferred
  // texture): its albedo, or 1 and its texture's layer, which holds the albedo times the
  // texture.
  void BindMaterial(const GlProgram& program, size_t m, int material_id, GLuint unit) {
    const MaterialTextures::Placement& texture = textures->Of(m, material_id);
    SetVec3(program, "albedo", texture.view != 0 ? Vec3d::Ones() : materials[m][material_id]->material.albedo);
    SetInt(program, "albedo_texture", static_cast<int>(unit));
    glBindTextureUnit(unit, texture.view);
  }
};

namespace {

// A shadow lookup moves its point 3 texels along the normal (frame.frag's ShadowVisibility).
constexpr double kShadowNormalOffsetTexels = 3.0;
// A point light's cone about the scene's bounding sphere at most this wide each side of its
// axis; a light nearer the sphere's centre has a cube map (ShadowMapIsCube). A spot light's
// own cone (SpotFramesItsCone) at most this wide too.
constexpr double kMaxConeHalfAngle = 60.0 * M_PI / 180.0;
// A directional light's or a point light's cone's depth is 16-bit, half the memory and cache
// traffic of a float (a frame shaded from scratch reads the map at every pixel): at any size
// up to 8192 its steps are under 0.1 of the normal offset on the examples' scenes and 0.16 at
// the far side of the widest cone (its near plane 0.15 bounding radii from the light),
// measured by ShadowDepthStepsAreFarBelowTheNormalOffset. A cube map's faces reach from 1e-3
// of the far distance, which needs float depth (0.16 there).
constexpr GLenum kOneViewShadowDepthFormat = GL_DEPTH_COMPONENT16;
constexpr GLenum kCubeShadowDepthFormat = GL_DEPTH_COMPONENT32F;
// A spot light framing its own cone may stand among the objects, its view reaching from 1e-3
// of the far distance as a cube map's face does: float depth.
constexpr GLenum kSpotShadowDepthFormat = GL_DEPTH_COMPONENT32F;

// Whether a spot light's shadow map frames the spot's own cone (its outer cone about its
// axis): where that cone is at most kMaxConeHalfAngle each side and narrower than the one
// about the scene's bounding sphere (or the light is so near the sphere's centre that a point
// light would have a cube map). A wider spot frames the scene as a point light does.
bool SpotFramesItsCone(const Box3d& bounds, const VirtualLight& light) {
  if (light.type != VirtualLight::Type::kSpot) return false;
  const double outer = light.outer_cone_deg * M_PI / 180.0;
  const double radius = 0.5 * bounds.sizes().norm();
  return outer <= kMaxConeHalfAngle && (light.position - bounds.center()).norm() * std::sin(outer) < radius;
}

// The cone a positional light's one-view shadow map frames (a perspective view from the
// light), for a light without a cube map: about the scene's bounding sphere (at least r /
// sin(kMaxConeHalfAngle) from its centre: ShadowMapIsCube), or a spot's own cone
// (SpotFramesItsCone); its unit axis, half angle and the depths along the axis that hold
// the scene's bounds (a spot's from 1e-3 of the far depth, as a cube map's faces).
struct LightCone {
  Vec3d axis = Vec3d::UnitZ();
  double half_angle = 0, near = 0, far = 0;
};
LightCone ConeOf(const VirtualLight& light, const Box3d& bounds) {
  const Vec3d centre = bounds.center();
  const double radius = 0.5 * bounds.sizes().norm();
  LightCone cone;
  if (SpotFramesItsCone(bounds, light)) {
    cone.axis = light.direction.normalized();
    cone.half_angle = light.outer_cone_deg * M_PI / 180.0;
    double nearest = std::numeric_limits<double>::infinity(), farthest = 0;
    for (int c = 0; c < 8; ++c) {
      const double depth = (bounds.corner(static_cast<Box3d::CornerType>(c)) - light.position).dot(cone.axis);
      nearest = std::min(nearest, depth);
      farthest = std::max(farthest, depth);
    }
    cone.far = std::max(1.01 * farthest, 1e-6 * radius);  // the scene behind the spot: a map of nothing
    cone.near = std::max(nearest, 1e-3 * cone.far);
    return cone;
  }
  const double distance = (light.position - centre).norm();
  cone.axis = (centre - light.position) / distance;
  cone.half_angle = std::asin(radius / distance);
  cone.near = std::max(distance - radius, 1e-3);
  cone.far = distance + radius;
  return cone;
}

// A directional light's shadow view: GL eye coordinates looking along the light at the
// scene's centre from 2 r before it, turned about the light's direction so that the square
// about the centre that holds the scene's bounds' eight corners is the smallest one
// (SmallestSquareAngle), and that square's half side.
struct DirectionalShadowView {
  Mat4d view_from_world;
  double half_extent = 0;
};

// The half side of the square about the origin holding `points` whose sides are turned by
// `angle` from the x and y axes: max |x cos a + y sin a|, |y cos a - x sin a|.
double HalfSideOfSquareAt(const std::array<Vec2d, 8>& points, double angle) {
  const double c = std::cos(angle), s = std::sin(angle);
  double half_side = 0;
  for (const Vec2d& p : points) {
    half_side = std::max({half_side, std::abs(c * p.x() + s * p.y()), std::abs(c * p.y() - s * p.x())});
  }
  return half_side;
}

// The angle in [0, pi/2) (a square's sides repeat every quarter turn) at which the square about
// the origin holding `points` is smallest: the best of 720 steps, then a golden-section search
// within a step on either side (the half side is a maximum of |sinusoids|, one smooth piece or
// the kink where two meet about a grid step's minimum). The first best step wins a tie, so an
// already smallest square at angle 0 stays at 0.
double SmallestSquareAngle(const std::array<Vec2d, 8>& points) {
  constexpr int kSteps = 720;
  constexpr double kStep = 0.5 * M_PI / kSteps;
  int best = 0;
  double best_half_side = HalfSideOfSquareAt(points, 0.0);
  for (int i = 1; i < kSteps; ++i) {
    const double half_side = HalfSideOfSquareAt(points, i * kStep);
    if (half_side < best_half_side * (1 - 1e-12)) {
      best = i;
      best_half_side = half_side;
    }
  }
  const double golden = 0.5 * (std::sqrt(5.0) - 1.0);
  double lo = (best - 1) * kStep, hi = (best + 1) * kStep;
  double a = hi - golden * (hi - lo), b = lo + golden * (hi - lo);
  double fa = HalfSideOfSquareAt(points, a), fb = HalfSideOfSquareAt(points, b);
  for (int i = 0; i < 60; ++i) {
    if (fa < fb) {  // the minimum is in [lo, b]
      hi = b;
      b = a;
      fb = fa;
      a = hi - golden * (hi - lo);
      fa = HalfSideOfSquareAt(points, a);
    } else {  // in [a, hi]
      lo = a;
      a = b;
      fa = fb;
      b = lo + golden * (hi - lo);
      fb = HalfSideOfSquareAt(points, b);
    }
  }
  const double refined = 0.5 * (lo + hi);
  return HalfSideOfSquareAt(points, refined) < best_half_side ? refined : best * kStep;
}

DirectionalShadowView ViewOf(const VirtualLight& light, const Box3d& bounds) {
  const Vec3d centre = bounds.center();
  const double radius = 0.5 * bounds.sizes().norm();
  const Vec3d forward = light.direction.normalized();
  const Vec3d eye = centre - forward * (2 * radius);
  // The view as LookAt makes it with the world's z (or y) up, then its corners in the image
  // plane (x right, y up) and the turn about the light that makes their square smallest.
  const Vec3d world_up = std::abs(forward.z()) > 0.99 ? Vec3d::UnitY() : Vec3d::UnitZ();
  const Vec3d right = forward.cross(world_up).normalized();
  const Vec3d up = right.cross(forward);
  std::array<Vec2d, 8> corners;
  for (int c = 0; c < 8; ++c) {
    const Vec3d from_centre = bounds.corner(static_cast<Box3d::CornerType>(c)) - centre;
    corners[c] = Vec2d(from_centre.dot(right), from_centre.dot(up));
  }
  const double angle = SmallestSquareAngle(corners);
  const Vec3d turned_up = std::cos(angle) * up - std::sin(angle) * right;
  Mat4d flip = Mat4d::Identity();
  flip(1, 1) = flip(2, 2) = -1;
  DirectionalShadowView view;
  view.view_from_world = flip * LookAt(eye, centre, turned_up).ToMatrix4();
  for (int c = 0; c < 8; ++c) {
    const Vec4d corner = view.view_from_world * bounds.corner(static_cast<Box3d::CornerType>(c)).homogeneous();
    view.half_extent = std::max({view.half_extent, std::abs(corner.x()), std::abs(corner.y())});
  }
  view.half_extent = std::max(view.half_extent, 1e-9 * radius);  // a point-like scene
  return view;
}

// A cube map's guard band: texels on each side of a face beyond its 90 degrees, as many as
// the filter reaches past the lookup point (the bilinear footprints of taps half a texel
// away); none for maps too small to spare them.
constexpr int kCubeGuardTexels = 2, kMinGuardedCubeSize = 8;
int CubeGuardTexels(int size) { return size >= kMinGuardedCubeSize ? kCubeGuardTexels : 0; }

// The depth along a point light's view (its clip w) at which ShadowTexelWidth measures a
// texel: the scene's centre's, at least the bounding radius; 1 for a directional light,
// whose clip w is 1 everywhere.
double TexelDepth(const Box3d& bounds, const VirtualLight& light) {
  if (!light.IsPositional()) return 1.0;
  return std::max((light.position - bounds.center()).norm(), 0.5 * bounds.sizes().norm());
}

// ShadowTexelWidth times the texels a map of `size` spends on the scene's view (`size` less
// a cube map's guard bands).
double TexelWidthTimesViewTexels(const Box3d& bounds, const VirtualLight& light) {
  if (!light.IsPositional()) return 2 * ViewOf(light, bounds).half_extent;
  const double depth = TexelDepth(bounds, light);
  if (ShadowMapIsCube(bounds, light)) return 2 * depth;  // tan 45 degrees
  return 2 * depth * std::tan(ConeOf(light, bounds).half_angle);
}

int ViewTexels(const Box3d& bounds, const VirtualLight& light, int size) {
  return ShadowMapIsCube(bounds, light) ? size - 2 * CubeGuardTexels(size) : size;
}

// Cube map face `face`'s GL eye coordinates about the light (looking along its axis a = face /
// 2, towards + for an even face): eye x, y, z = (-sign d_{a+1}, d_{a+2}, -sign d_a) for the
// direction d from the light, so that -z_eye, the clip w, is |d_a| where the face holds d.
// frame.frag's CubeShadowCoord mirrors it.
Mat4d CubeFaceViewFromWorld(const Vec3d& light_position, int face) {
  const int axis = face / 2;
  const double sign = face % 2 == 0 ? 1.0 : -1.0;
  Mat3d rotation;
  rotation.row(0) = -sign * Vec3d::Unit((axis + 1) % 3);
  rotation.row(1) = Vec3d::Unit((axis + 2) % 3);
  rotation.row(2) = -sign * Vec3d::Unit(axis);
  Mat4d view = Mat4d::Identity();
  view.topLeftCorner<3, 3>() = rotation;
  view.topRightCorner<3, 1>() = -rotation * light_position;
  return view;
}

// Whether cube map face `face` (widened to tan(half field of view) `face_tan`) holds some
// direction within a spot light's outer cone: the angle between the face's axis and the
// spot's at most the outer cone's half angle plus the face's corner's angle from its axis.
// Every face for a point light.
bool CubeFaceSeesTheCone(const VirtualLight& light, int face, double face_tan) {
  if (light.type != VirtualLight::Type::kSpot) return true;
  const Vec3d face_axis = (face % 2 == 0 ? 1.0 : -1.0) * Vec3d::Unit(face / 2);
  const double between = std::acos(std::clamp(face_axis.dot(light.direction.normalized()), -1.0, 1.0));
  const double corner = std::atan(face_tan * std::sqrt(2.0));
  return between <= light.outer_cone_deg * M_PI / 180.0 + corner;
}

// Whether two lights differ at most in their intensities, so that frame.frag's S_l (its
// LightFactor and e_l: direction, shadows, fall-off and cone) is the same for both.
bool LitAlike(const VirtualLight& a, const VirtualLight& b) {
  return a.type == b.type && a.position == b.position && a.direction == b.direction &&
         a.inner_cone_deg == b.inner_cone_deg && a.outer_cone_deg == b.outer_cone_deg && a.shadows == b.shadows;
}

}  // namespace

bool ShadowMapIsCube(const Box3d& bounds, const VirtualLight& light) {
  if (!light.IsPositional() || SpotFramesItsCone(bounds, light)) return false;
  const double radius = 0.5 * bounds.sizes().norm();
  return (light.position - bounds.center()).norm() * std::sin(kMaxConeHalfAngle) <= radius;
}

double ShadowTexelWidth(const Box3d& bounds, const VirtualLight& light, int size) {
  return TexelWidthTimesViewTexels(bounds, light) / std::max(ViewTexels(bounds, light, size), 1);
}

// frame.frag's ShadowVisibility: the tent (2 x 2 bilinear comparison taps half a texel apart,
// over 3 x 3 texels) turns from lit to shadowed over 2 texels across an edge that runs along
// the map's rows or columns, one bilinear tap over 1: an edge is at least this wide.
double ShadowEdgeTexels(ShadowFilter filter) { return filter == ShadowFilter::kTent ? 2.0 : 1.0; }

double ShadowEdgeWidth(const Box3d& bounds, const VirtualLight& light, int size, ShadowFilter filter) {
  return ShadowEdgeTexels(filter) * ShadowTexelWidth(bounds, light, size);
}

int ShadowMapSizeForEdgeWidth(const Box3d& bounds, const VirtualLight& light, double edge_width, ShadowFilter filter) {
  SL_CHECK_GT(edge_width, 0.0);
  const double texels = ShadowEdgeTexels(filter) * TexelWidthTimesViewTexels(bounds, light) / edge_width;
  double size = std::ceil(texels * (1 - 1e-12));  // a size's own edge width gives that size back
  // A cube map's guard bands on top, where the map is large enough to have them.
  if (ShadowMapIsCube(bounds, light) && size + 2 * kCubeGuardTexels >= kMinGuardedCubeSize) {
    size += 2 * kCubeGuardTexels;
  }
  return static_cast<int>(std::min(size, double(std::numeric_limits<int>::max())));
}

ProjectorRenderer::ProjectorRenderer(const std::vector<TriangleMesh>& meshes, const std::vector<double>& reflectance,
                                     const ResolvedAppearance& appearance, const RendererOptions& options)
    : impl_(std::make_unique<Impl>()) {
  SL_CHECK_EQ(meshes.size(), reflectance.size());
  SL_CHECK_GE(options.cached_views, 0);
  impl_->max_frame_parts = options.cached_views;
  impl_->pass_clock.timed = options.time_passes;
  impl_->cos_levels = options.skip_unlit_pixels && epoxy_has_gl_extension("GL_ARB_shader_stencil_export");
  impl_->write_frames_to_buffer = options.write_frames_to_buffer;
  glGetIntegerv(GL_MAX_TEXTURE_BUFFER_SIZE, &impl_->max_buffer_texels);
  SL_CHECK_EQ(meshes.size(), appearance.materials.size());
  impl_->appearance = appearance;
  for (size_t m = 0; m < meshes.size(); ++m) {
    const TriangleMesh& mesh = meshes[m];
    mesh.Validate();
    impl_->bounds.extend(mesh.Bounds());
    GpuMesh gpu;
    gpu.bounds = mesh.Bounds();
    gpu.closed_outward = IsClosedAndOutward(mesh);
    if (gpu.closed_outward) {
      gpu.solid_mesh.positions = mesh.positions;
      gpu.solid_mesh.triangles = mesh.triangles;
      gpu.solid_mesh.material_ids.assign(mesh.num_triangles(), 0);
      gpu.solid_mesh.material_names = {"solid"};
    }
    // Interleaved position, normal, uv.
    std::vector<float> vertices;
    vertices.reserve(mesh.num_vertices() * 8);
    for (size_t v = 0; v < mesh.num_vertices(); ++v) {
      const Vec3f& p = mesh.positions[v];
      const Vec3f n = mesh.has_normals() ? mesh.normals[v] : Vec3f::UnitZ();
      const Vec2f uv = mesh.has_uvs() ? mesh.uvs[v] : Vec2f::Zero();
      vertices.insert(vertices.end(), {p.x(), p.y(), p.z(), n.x(), n.y(), n.z(), uv.x(), uv.y()});
    }
    // Triangles sorted by material group, one draw per group.
    std::vector<int> order(mesh.num_triangles());
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return mesh.material_ids[a] < mesh.material_ids[b]; });
    std::vector<uint32_t> indices;
    indices.reserve(order.size() * 3);
    for (size_t k = 0; k < order.size(); ++k) {
      const int t = order[k];
      if (gpu.groups.empty() || gpu.groups.back().material_id != mesh.material_ids[t]) {
        gpu.groups.push_back({mesh.material_ids[t], static_cast<GLsizei>(indices.size()), 0, static_cast<int>(k)});
      }
      for (int c = 0; c < 3; ++c) indices.push_back(static_cast<uint32_t>(mesh.triangles[t][c]));
      gpu.groups.back().count += 3;
    }
    gpu.original_triangle = order;
    glNamedBufferStorage(gpu.vertices.id(), static_cast<GLsizeiptr>(vertices.size() * sizeof(float)), vertices.data(), 0);
    glNamedBufferStorage(gpu.indices.id(), static_cast<GLsizeiptr>(indices.size() * sizeof(uint32_t)), indices.data(), 0);
    const GLuint vao = gpu.vao.id();
    glVertexArrayVertexBuffer(vao, 0, gpu.vertices.id(), 0, 8 * sizeof(float));
    glVertexArrayElementBuffer(vao, gpu.indices.id());
    for (GLuint a = 0; a < 3; ++a) {
      glEnableVertexArrayAttrib(vao, a);
      glVertexArrayAttribFormat(vao, a, a == 2 ? 2 : 3, GL_FLOAT, GL_FALSE, a * 3 * sizeof(float));
      glVertexArrayAttribBinding(vao, a, 0);
    }
    impl_->meshes.push_back(std::move(gpu));
    std::vector<const ResolvedMaterial*> mesh_materials;
    for (const ResolvedMaterial& material : impl_->appearance.materials[m]) mesh_materials.push_back(&material);
    impl_->materials.push_back(mesh_materials);
  }
  impl_->textures.emplace(impl_->materials, options.deferred_texture_sizes);

  // The material table: per slot (column) the specular colour and shininess (row 0), the
  // mesh's reflectance and where the material's base colour is for the shading pass (row 1:
  // the deferred group, -1 for none, and the layer).
  int num_slots = 0;
  for (size_t m = 0; m < meshes.size(); ++m) {
    impl_->slot_base.push_back(num_slots);
    num_slots += static_cast<int>(impl_->materials[m].size());
  }
  SL_CHECK_MSG(num_slots <= kMaxMaterialSlots, "at most {} materials (over all meshes) are rendered, found {}",
               kMaxMaterialSlots, num_slots);
  ImageF table(std::max(num_slots, 1), 2, 4, 0.f);
  for (size_t m = 0; m < meshes.size(); ++m) {
    for (size_t i = 0; i < impl_->materials[m].size(); ++i) {
      const SurfaceMaterial& material = impl_->materials[m][i]->material;
      const int slot = impl_->slot_base[m] + static_cast<int>(i);
      for (int c = 0; c < 3; ++c) table.at(slot, 0, c) = static_cast<float>(material.specular[c]);
      table.at(slot, 0, 3) = static_cast<float>(material.shininess);
      table.at(slot, 1, 0) = static_cast<float>(reflectance[m]);
      const MaterialTextures::Placement& texture = impl_->textures->Of(m, i);
      table.at(slot, 1, 1) = texture.deferred ? static_cast<float>(texture.group) : -1.f;
      table.at(slot, 1, 2) = static_cast<float>(texture.layer);
      impl_->any_specular = impl_->any_specular || !material.specular.isZero();
    }
  }
  impl_->material_table = UploadTexture(table, GL_RGBA32F, false, false, RowOrder::kTopFirst);

  GLint max_texture_size = 0;
  glGetIntegerv(GL_MAX_TEXTURE_SIZE, &max_texture_size);
  SL_CHECK_MSG(options.shadow_map_size >= 1 && options.shadow_map_size <= max_texture_size,
               "shadow maps of 1..{} texels per side are rendered (GL_MAX_TEXTURE_SIZE), asked for {}",
               max_texture_size, options.shadow_map_size);
  impl_->shadow_map_size = options.shadow_map_size;
  impl_->shadow_filter = options.shadow_filter;
  SetLights(impl_->appearance.lights);
}

void ProjectorRenderer::SetLights(const std::vector<VirtualLight>& lights) {
  SL_CHECK_MSG(lights.size() <= static_cast<size_t>(kMaxVirtualLights), "at most {} virtual lights are rendered, found {}",
               kMaxVirtualLights, lights.size());
  const std::vector<VirtualLight> old_lights = impl_->appearance.lights;  // `lights` may be these (the constructor's)
  impl_->appearance.lights = lights;
  // Shadow maps: a perspective view from a point light framing the scene's bounding sphere
  // (a spot light's: its own cone where that is narrower), six about a light among the objects,
  // an orthographic one along a directional light framing the scene's bounds. A light's map (texture and
  // framebuffer) is kept from the previous lights, and drawn again where the light moved.
  const double radius = 0.5 * impl_->bounds.sizes().norm();
  impl_->shadow_maps.resize(lights.size());
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  impl_->pass_clock.Begin();
  bool drew_maps = false;
  for (size_t i = 0; i < lights.size(); ++i) {
    const VirtualLight& light = lights[i];
    ShadowMap& map = impl_->shadow_maps[i];
    if (!light.shadows) {
      map.size = 0;
      continue;
    }
    const int size = impl_->shadow_map_size;
    map.size = size;
    // A light that changed only its intensity keeps its map.
    if (map.drawn_for && map.drawn_for->type == light.type && map.drawn_for->position == light.position &&
        map.drawn_for->direction == light.direction && map.drawn_for->outer_cone_deg == light.outer_cone_deg) {
      continue;
    }
    map.clip_from_world.clear();
    if (ShadowMapIsCube(impl_->bounds, light)) {
      // Six faces about the light, from just off it to the farthest corner of the bounds.
      double far = 0;
      for (int c = 0; c < 8; ++c) {
        far = std::max(far, (impl_->bounds.corner(static_cast<Box3d::CornerType>(c)) - light.position).norm());
      }
      far = std::max(1.01 * far, 1e-6 * radius);
      const double near = 1e-3 * far;
      map.face_tan = double(size) / (size - 2 * CubeGuardTexels(size));
      Mat4d projection = Mat4d::Zero();
      projection(0, 0) = projection(1, 1) = 1.0 / map.face_tan;
      projection(2, 2) = -(far + near) / (far - near);
      projection(2, 3) = -2 * far * near / (far - near);
      projection(3, 2) = -1.0;
      map.depth_a = far / (far - near);  // window depth 0.5 ndc z + 0.5 at clip w = m: depth_a + depth_b / m
      map.depth_b = -far * near / (far - near);
      for (int face = 0; face < 6; ++face) {
        map.clip_from_world.push_back(projection * CubeFaceViewFromWorld(light.position, face));
      }
    } else if (light.IsPositional()) {
      const LightCone cone = ConeOf(light, impl_->bounds);
      const Vec3d up = std::abs(cone.axis.z()) > 0.99 ? Vec3d::UnitY() : Vec3d::UnitZ();
      PinholeCamera camera;
      camera.width = camera.height = size;
      camera.fx = camera.fy = 0.5 * size / std::tan(cone.half_angle);
      camera.cx = camera.cy = 0.5 * size;
      const GlCameraMatrices m =
          MakeGlCameraMatrices(camera, LookAt(light.position, light.position + cone.axis, up), cone.near, cone.far);
      map.clip_from_world.push_back(m.ClipFromWorld());
    } else {
      const DirectionalShadowView shadow_view = ViewOf(light, impl_->bounds);
      Mat4d projection = Mat4d::Zero();
      projection(0, 0) = projection(1, 1) = 1.0 / shadow_view.half_extent;
      projection(2, 2) = -2.0 / (4 * radius);
      projection(2, 3) = -1.0;  // z_e in [-4r, 0] -> [-1, 1]
      projection(3, 3) = 1.0;
      map.clip_from_world.push_back(projection * shadow_view.view_from_world);
    }
    map.normal_offset_per_w =
        kShadowNormalOffsetTexels * ShadowTexelWidth(impl_->bounds, light, size) / TexelDepth(impl_->bounds, light);
    const GLenum one_view_format = SpotFramesItsCone(impl_->bounds, light) ? kSpotShadowDepthFormat : kOneViewShadowDepthFormat;
    const bool made = map.cube() ? map.cube_depth_made : map.depth_format == one_view_format;
    if (!made) {
      if (!map.cube() && map.depth_format != 0) map.depth = GlTexture();  // storage of another format
      const GLuint texture = map.cube() ? map.cube_depth.id() : map.depth.id();
      if (map.cube()) {
        glTextureStorage3D(texture, 1, kCubeShadowDepthFormat, size, size, 6);
      } else {
        glTextureStorage2D(texture, 1, one_view_format, size, size);
      }
      CheckTextureStorage(texture, map.cube() ? "cube shadow map face (six of them)" : "shadow map", size, size);
      glTextureParameteri(texture, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
      glTextureParameteri(texture, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
      glTextureParameteri(texture, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
      glTextureParameteri(texture, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
      glTextureParameteri(texture, GL_TEXTURE_COMPARE_MODE, GL_COMPARE_REF_TO_TEXTURE);
      glTextureParameteri(texture, GL_TEXTURE_COMPARE_FUNC, GL_LEQUAL);
      if (map.cube()) {
        map.cube_depth_made = true;
      } else {
        map.depth_format = one_view_format;
      }
      glNamedFramebufferDrawBuffer(map.framebuffer.id(), GL_NONE);  // depth only
    }
    glViewport(0, 0, size, size);
    glEnable(GL_POLYGON_OFFSET_FILL);
    // One unit of depth and no slope term: the normal offset keeps surfaces from shadowing
    // themselves. A slope-scaled term grows without bound where a surface turns edge-on to the
    // light, at every occluder's silhouette, and pushed the silhouette's depth back so far that
    // its shadow's edge came off lit (coarse maps, ShadowNormalOffset's test).
    glPolygonOffset(0.0f, 1.0f);
    impl_->depth.Use();
    const std::optional<Vec3d> eye = light.IsPositional() ? std::optional<Vec3d>(light.position) : std::nullopt;
    map.faces_drawn = 0;
    drew_maps = true;
    for (size_t face = 0; face < map.clip_from_world.size(); ++face) {
      const bool draw = !map.cube() || CubeFaceSeesTheCone(light, static_cast<int>(face), map.face_tan);
      map.faces_drawn += draw;
      if (map.cube()) {
        glNamedFramebufferTextureLayer(map.framebuffer.id(), GL_DEPTH_ATTACHMENT, map.cube_depth.id(), 0,
                                       static_cast<GLint>(face));
      } else {
        glNamedFramebufferTexture(map.framebuffer.id(), GL_DEPTH_ATTACHMENT, map.depth.id(), 0);
      }
      glBindFramebuffer(GL_FRAMEBUFFER, map.framebuffer.id());
      const float one = 1.0f;
      glClearNamedFramebufferfv(map.framebuffer.id(), GL_DEPTH, 0, &one);
      if (!draw) continue;  // cleared to the far depth
      SetMatrix(impl_->depth, "clip_from_world", map.clip_from_world[face]);
      impl_->DrawNearestSurfaces(eye, [](size_t, const GpuGroup&) {});
    }
    glDisable(GL_POLYGON_OFFSET_FILL);
    glBindFramebuffer(GL_FRAMEBUFFER, 0);
    map.drawn_for = light;
  }
  impl_->pass_clock.End(&PassTimes::shadow_maps_ms);
  if (!drew_maps) impl_->pass_clock.times.shadow_maps_ms = 0;
  LightSetVariant& set = impl_->light_set;
  set = {static_cast<int>(lights.size()), 0, 0, 0, 0, impl_->shadow_filter == ShadowFilter::kBilinear};
  for (size_t i = 0; i < lights.size(); ++i) {
    if (lights[i].IsPositional()) set.point_bits |= 1 << i;
    if (lights[i].type == VirtualLight::Type::kSpot) set.spot_bits |= 1 << i;
    if (impl_->shadow_maps[i].size > 0) set.shadow_bits |= 1 << i;
    if (impl_->shadow_maps[i].size > 0 && impl_->shadow_maps[i].cube()) set.cube_bits |= 1 << i;
  }
  // The kept parts' a and S hold for lights that changed only their intensities (S leaves
  // them out); a light that changed otherwise makes its own S stale, to be shaded anew from
  // the kept geometry pass; a change in the number of lights, all of them.
  if (lights.size() != old_lights.size()) {
    for (auto& part : impl_->frame_parts) part->SetNumLights(static_cast<int>(lights.size()));
  } else {
    unsigned moved = 0;
    for (size_t i = 0; i < lights.size(); ++i) moved |= LitAlike(lights[i], old_lights[i]) ? 0u : 1u << i;
    for (auto& part : impl_->frame_parts) part->stale_lights |= moved;
  }
}

ProjectorRenderer::~ProjectorRenderer() = default;

Coverage ProjectorRenderer::RenderCoverage(const PinholeCamera& camera, const Rigid3d& proj_from_world, double theta_max_deg) {
  const int w = camera.width, h = camera.height;
  double near = 0, far = 0;
  DepthRangeForBounds(proj_from_world, impl_->bounds, &near, &far);
  const GlCameraMatrices matrices = MakeGlCameraMatrices(camera, proj_from_world, near, far);
  GlTexture point = MakeTarget(GL_RGBA32F, w, h), normal = MakeTarget(GL_RGBA32F, w, h);
  GlTexture ids = MakeTarget(GL_RGBA32I, w, h), uv = MakeTarget(GL_RGBA32F, w, h);
  GlRenderbuffer depth;
  RenderbufferDepthStorage(depth, w, h);
  GlFramebuffer framebuffer;
  glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT0, point.id(), 0);
  glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT1, normal.id(), 0);
  glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT2, ids.id(), 0);
  glNamedFramebufferTexture(framebuffer.id(), GL_COLOR_ATTACHMENT3, uv.id(), 0);
  glNamedFramebufferRenderbuffer(framebuffer.id(), GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, depth.id());
  const GLenum buffers[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2, GL_COLOR_ATTACHMENT3};
  glNamedFramebufferDrawBuffers(framebuffer.id(), 4, buffers);
  SL_CHECK_EQ(glCheckNamedFramebufferStatus(framebuffer.id(), GL_FRAMEBUFFER), GLenum(GL_FRAMEBUFFER_COMPLETE));
  const float no_point[4] = {0, 0, 0, std::numeric_limits<float>::infinity()};
  const float zero[4] = {0, 0, 0, 0};
  const GLint no_ids[4] = {-1, -1, -1, 0};
  glClearNamedFramebufferfv(framebuffer.id(), GL_COLOR, 0, no_point);
  glClearNamedFramebufferfv(framebuffer.id(), GL_COLOR, 1, zero);
  glClearNamedFramebufferiv(framebuffer.id(), GL_COLOR, 2, no_ids);
  glClearNamedFramebufferfv(framebuffer.id(), GL_COLOR, 3, zero);
  const float one = 1.0f;
  glClearNamedFramebufferfv(framebuffer.id(), GL_DEPTH, 0, &one);

  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer.id());
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  const GlProgram& program = impl_->coverage;
  program.Use();
  SetMatrix(program, "clip_from_world", matrices.ClipFromWorld());
  SetVec3(program, "projector_centre", proj_from_world.InverseOrigin());
  const Mat34d rows = proj_from_world.ToMatrix3x4();
  glProgramUniform4f(program.id(), program.Location("depth_row"), float(rows(2, 0)), float(rows(2, 1)), float(rows(2, 2)), float(rows(2, 3)));
  SetFloat(program, "cos_theta_max", std::cos(theta_max_deg * M_PI / 180.0));
  // The nearest surfaces only, as the geometry pass keeps them: from outside a closed solid the
  // first surface along a ray faces the projector, so culling its back faces changes no pixel.
  impl_->DrawNearestSurfaces(proj_from_world.InverseOrigin(), [&](size_t m, const GpuGroup& g) {
    SetInt(program, "object_id", static_cast<int>(m));
    SetInt(program, "material_id", g.material_id);
    SetInt(program, "triangle_base", g.first_triangle);
  });
  glBindFramebuffer(GL_FRAMEBUFFER, 0);

  ImageF points, normals, uvs;
  Image<int32_t> id_image;
  ReadTexture<float>(point, w, h, 4, GL_RGBA, GL_FLOAT, nullptr, &points);
  ReadTexture<float>(normal, w, h, 4, GL_RGBA, GL_FLOAT, nullptr, &normals);
  ReadTexture<int32_t>(ids, w, h, 4, GL_RGBA_INTEGER, GL_INT, nullptr, &id_image);
  ReadTexture<float>(uv, w, h, 4, GL_RGBA, GL_FLOAT, nullptr, &uvs);
  Coverage coverage;
  coverage.width = w;
  coverage.height = h;
  const size_t n = size_t(w) * h;
  coverage.point_in_world.resize(n);
  coverage.normal_in_world.resize(n);
  coverage.depth.resize(n);
  coverage.object_id.resize(n);
  coverage.triangle.resize(n);
  coverage.material_id.resize(n);
  coverage.uv.resize(n);
  coverage.cos_theta.resize(n);
  coverage.lit.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const float* p = points.data() + 4 * i;
    const float* q = normals.data() + 4 * i;
    const int32_t* d = id_image.data() + 4 * i;
    coverage.object_id[i] = d[0];
    coverage.point_in_world[i] = Vec3f(p[0], p[1], p[2]);
    coverage.depth[i] = d[0] >= 0 ? p[3] : std::numeric_limits<float>::infinity();
    coverage.normal_in_world[i] = Vec3f(q[0], q[1], q[2]);
    coverage.cos_theta[i] = q[3];
    coverage.triangle[i] = d[0] >= 0 ? impl_->meshes[d[0]].original_triangle[d[1]] : -1;
    coverage.material_id[i] = d[2];
    coverage.lit[i] = static_cast<uint8_t>(d[3]);
    coverage.uv[i] = Vec2f(uvs.data()[4 * i], uvs.data()[4 * i + 1]);
  }
  return coverage;
}

void ProjectorRenderer::DrawLinearFrame(const PinholeCamera& camera_in, const Rigid3d& proj_from_world,
                                        const FrameOptions& options, int k, unsigned target_color,
                                        std::optional<double> encode_brightness) {
  const PinholeCamera camera = camera_in.Scaled(k, k * camera_in.width, k * camera_in.height);
  const int w = camera.width, h = camera.height;
  double near = 0, far = 0;
  DepthRangeForBounds(proj_from_world, impl_->bounds, &near, &far);
  const GlCameraMatrices matrices = MakeGlCameraMatrices(camera, proj_from_world, near, far);
  const Vec3d projector_centre = proj_from_world.InverseOrigin();
  const bool has_weights = options.weights != nullptr;
  if (has_weights) {
    const ImageF& image = *options.weights;
    SL_CHECK(image.width() == camera_in.width && image.height() == camera_in.height && image.channels() == 1);
  }

  // Part mode (frame.frag): 0 without kept parts (or with supersampling), 2 where this view's
  // kept part holds for this frame, 3 where it holds but for the S of lights that moved (and
  // some light did not), 1 (shade all and keep the part) otherwise.
  FramePart* part = k == 1 && impl_->max_frame_parts > 0 ? &impl_->FramePartOf(camera, proj_from_world) : nullptr;
  const unsigned all_lights = (1u << impl_->appearance.lights.size()) - 1;
  int part_mode = 0;
  unsigned stale_lights = 0;
  if (part != nullptr) {
    stale_lights = part->stale_lights & all_lights;
    if (!part->Holds(options) || (stale_lights == all_lights && all_lights != 0)) {
      part_mode = 1;
      stale_lights = 0;
      part->Keep(options);
    } else {
      part_mode = stale_lights != 0 ? 3 : 2;
    }
    part->stale_lights = 0;  // this frame shades them
  }
  impl_->last_frame_reused_part = part_mode == 2;
  impl_->last_frame_shaded_lights = part_mode == 2 ? 0 : part_mode == 3 ? stale_lights : all_lights;
  // The weights: the part's (uploaded where they changed), or the renderer's.
  const GLuint weight_texture =
      has_weights ? (part != nullptr ? part->weights : impl_->weights).Holding(*options.weights).id() : 0;
  const bool lut = !options.response.lut.empty();
  GeometryBuffer& geometry = part != nullptr ? part->geometry : impl_->ScratchGeometryBuffer(w, h);
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);

  // The geometry pass: the nearest surface per pixel. A kept part comes with its view's,
  // which the scene (fixed at construction) does not change.
  if (part == nullptr || !part->geometry_drawn) {
    impl_->pass_clock.Begin();
    glBindFramebuffer(GL_FRAMEBUFFER, geometry.geometry.id());
    glClearNamedFramebufferfi(geometry.geometry.id(), GL_DEPTH_STENCIL, 0, 1.0f, 0);
    glDepthFunc(GL_LESS);
    if (impl_->cos_levels) {  // the nearest fragment's stencil value, gbuffer.frag's
      glEnable(GL_STENCIL_TEST);
      glStencilFunc(GL_ALWAYS, 0, 0xff);
      glStencilOp(GL_KEEP, GL_KEEP, GL_REPLACE);
    }
    const Mat34d rows = proj_from_world.ToMatrix3x4();
    impl_->DrawNearestSurfaces(projector_centre, [&](size_t m, const GpuGroup& g) {
      const GlProgram& program = impl_->GeometryProgram(m, g.material_id);
      program.Use();
      SetMatrix(program, "clip_from_world", matrices.ClipFromWorld());
      glProgramUniform4f(program.id(), program.Location("depth_row"), float(rows(2, 0)), float(rows(2, 1)),
                         float(rows(2, 2)), float(rows(2, 3)));
      glProgramUniform1ui(program.id(), program.Location("slot"), static_cast<GLuint>(impl_->slot_base[m] + g.material_id));
      if (impl_->cos_levels) SetVec3(program, "projector_centre", projector_centre);
      impl_->BindMaterial(program, m, g.material_id, 0);
    });
    impl_->pass_clock.End(&PassTimes::geometry_ms);
    glDisable(GL_STENCIL_TEST);
    if (part != nullptr) part->geometry_drawn = true;
  }

  // The shading pass, once per covered pixel (frame.frag).
  // A kept part's first frame resolves its surface texels where some texture is deferred, so
  // that its later frames sample no textures (modes 2 and 3 come after a mode 1).
  const bool surface_resolved = part != nullptr && part->surface_resolved;
  const bool resolve_surface = part_mode == 1 && !surface_resolved && impl_->textures->num_deferred_groups() > 0;
  // The stencil test leaves out the pixels that cannot be lit, but where the frame resolves
  // its surface texels, which must be resolved everywhere for a later frame's theta_max. A
  // kept part's pixels left out hold what its last mode 1 wrote there, but the kept part's
  // theta_max is its frames' and so is the stencil reference: no frame reads them.
  const bool stencil_leaves_unlit = impl_->cos_levels && !resolve_surface;
  const bool output_buffer = target_color == 0;
  SL_CHECK(!output_buffer || (k == 1 && encode_brightness.has_value()));
  const GlProgram& program = impl_->FrameProgram(has_weights, encode_brightness.has_value(), lut, part_mode, stale_lights,
                                                 surface_resolved, resolve_surface, stencil_leaves_unlit, output_buffer);
  program.Use();
  impl_->BindResponseLut(options.response, 6);
  const Eigen::Matrix3f world_ray_f = WorldRayFromWindow(camera, proj_from_world).cast<float>();
  glProgramUniformMatrix3fv(program.id(), program.Location("world_ray_from_fragcoord"), 1, GL_FALSE, world_ray_f.data());
  SetVec3(program, "viewer_position", options.viewer_position);
  SetVec3(program, "ambient", impl_->appearance.ambient);
  SetVec3(program, "projector_centre", projector_centre);
  SetFloat(program, "cos_theta_max", std::cos(options.theta_max_deg * M_PI / 180.0));
  SetFloat(program, "inverse_max_intensity", 1.0 / options.response.max_intensity);
  SetVec3(program, "inverse_gain", options.response.gain.cwiseInverse());
  SetInt(program, "weight_texture", 1);
  SetInt(program, "supersampling", k);
  SetInt(program, "weight_rows", camera_in.height);
  glProgramUniform2i(program.id(), program.Location("frame_size"), camera_in.width, camera_in.height);
  SetFloat(program, "brightness", encode_brightness.value_or(1.0));
  SetResponse(program, options.response, 6);
  SetInt(program, "part_lights_0", 7);
  SetInt(program, "part_lights_1", 8);
  SetInt(program, "gbuffer_surface", 9);
  SetInt(program, "material_table", 10);
  // Every shadow sampler gets its own unit (2..5, cube maps 11..14) even when unused: a unit
  // must not hold samplers of two types.
  for (int i = 0; i < 4; ++i) {
    SetInt(program, fmt::format("light_shadow_map[{}]", i), 2 + i);
    SetInt(program, fmt::format("light_cube_shadow_map[{}]", i), 11 + i);
  }
  const auto& lights = impl_->appearance.lights;
  for (size_t i = 0; i < lights.size(); ++i) {
    const std::string index = fmt::format("[{}]", i);
    SetVec3(program, "light_position" + index, lights[i].position);
    SetVec3(program, "direction_to_light" + index, -lights[i].direction.normalized());
    SetVec3(program, "light_intensity" + index, lights[i].intensity);
    const SpotCone spot = SpotConeOf(lights[i]);
    SetVec3(program, "spot_axis" + index, lights[i].direction.normalized());
    SetFloat(program, "spot_scale" + index, spot.scale);
    SetFloat(program, "spot_offset" + index, spot.offset);
    const ShadowMap& map = impl_->shadow_maps[i];
    const bool one_view = map.size > 0 && !map.cube();
    SetMatrix(program, "light_clip_from_world" + index, one_view ? map.clip_from_world[0] : Mat4d::Identity());
    SetFloat(program, "cube_face_tan" + index, map.face_tan);
    glProgramUniform2f(program.id(), program.Location("cube_face_depth" + index), static_cast<float>(map.depth_a),
                       static_cast<float>(map.depth_b));
    SetFloat(program, "shadow_texel" + index, map.size > 0 ? 1.0 / map.size : 0.0);
    SetFloat(program, "shadow_normal_offset" + index, map.size > 0 ? map.normal_offset_per_w : 0.0);
  }
  glBindTextureUnit(1, weight_texture);
  for (size_t i = 0; i < impl_->shadow_maps.size(); ++i) {
    const ShadowMap& map = impl_->shadow_maps[i];
    glBindTextureUnit(static_cast<GLuint>(2 + i), map.size > 0 && !map.cube() ? map.depth.id() : 0);
    glBindTextureUnit(static_cast<GLuint>(11 + i), map.size > 0 && map.cube() ? map.cube_depth.id() : 0);
  }
  const bool reads_part = part_mode == 2 || part_mode == 3;
  glBindTextureUnit(7, reads_part ? part->lights_0.id() : 0);
  glBindTextureUnit(8, reads_part ? part->lights_1.id() : 0);
  glBindTextureUnit(9, geometry.surface.id());
  glBindTextureUnit(10, impl_->material_table.id());
  if (!surface_resolved) {  // else the program samples no textures
    for (int g = 0; g < impl_->textures->num_deferred_groups(); ++g) {
      SetInt(program, fmt::format("deferred_textures[{}]", g), static_cast<int>(MaterialTextures::kFirstDeferredUnit) + g);
    }
    impl_->textures->BindDeferredGroups(MaterialTextures::kFirstDeferredUnit);
  }

  const bool writes_part = part_mode == 1 || part_mode == 3;
  if (writes_part) part->DrawTo(resolve_surface);
  const GLuint framebuffer = writes_part ? part->write.id() : geometry.shade.id();
  glNamedFramebufferTexture(framebuffer, GL_COLOR_ATTACHMENT0, target_color, 0);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glDepthMask(GL_FALSE);
  glDepthFunc(GL_GREATER);  // the triangle at the far plane passes where a surface is nearer
  // Scissored to where the scene can land: a CPU driver otherwise tests depth over the whole frame.
  const WindowRect rect = WindowRectOfBounds(camera, proj_from_world, impl_->bounds);
  glEnable(GL_SCISSOR_TEST);
  glScissor(rect.x, rect.y, rect.width, rect.height);
  // Mode 3 reads and writes the part's textures, a resolving frame its surface texels: each
  // pixel reads its own texel once, then writes it, which GL 4.5 defines after a barrier (the
  // last writes made visible).
  if (part_mode == 3 || resolve_surface) glTextureBarrier();
  if (stencil_leaves_unlit) {
    glEnable(GL_STENCIL_TEST);
    glStencilFunc(GL_LEQUAL, StencilReferenceOf(options.theta_max_deg), 0xff);  // passes where ref <= value
    glStencilOp(GL_KEEP, GL_KEEP, GL_KEEP);
  }
  impl_->pass_clock.Begin(/*count_samples=*/true);
  glBindVertexArray(impl_->empty_vao.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  impl_->pass_clock.End(&PassTimes::shading_ms);
  glDisable(GL_STENCIL_TEST);
  if (resolve_surface) part->surface_resolved = true;
  glBindVertexArray(0);
  glDisable(GL_SCISSOR_TEST);
  glDepthMask(GL_TRUE);
  glDepthFunc(GL_LESS);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

ImageF ProjectorRenderer::RenderLinearFrame(const PinholeCamera& camera_in, const Rigid3d& proj_from_world,
                                           const FrameOptions& options) {
  const int k = std::max(1, options.supersampling);
  const int w = camera_in.width * k, h = camera_in.height * k;
  impl_->pass_clock.StartFrame();
  RenderTarget& target = impl_->ClearedTarget(GL_RGBA32F, w, h);
  DrawLinearFrame(camera_in, proj_from_world, options, k, target.color.id(), std::nullopt);
  ImageF rgba;
  ReadTexture<float>(target.color, w, h, k == 1 ? 3 : 4, GL_RGBA, GL_FLOAT, &impl_->staging_float, &rgba);
  if (k == 1) return rgba;
  // Box filter k x k samples into one pixel.
  ImageF linear(camera_in.width, camera_in.height, 3, 0.f);
  const float norm = 1.0f / float(k * k);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      for (int c = 0; c < 3; ++c) linear.at(x / k, y / k, c) += norm * rgba.at(x, y, c);
    }
  }
  return linear;
}

Image16 ProjectorRenderer::RenderEncodedFrame(const PinholeCamera& camera, const Rigid3d& proj_from_world,
                                              const FrameOptions& options, double brightness) {
  Image16 frame;
  RenderEncodedFrame(camera, proj_from_world, options, brightness, &frame);
  return frame;
}

void ProjectorRenderer::RenderEncodedFrame(const PinholeCamera& camera, const Rigid3d& proj_from_world,
                                           const FrameOptions& options, double brightness, Image16* frame) {
  impl_->pass_clock.StartFrame();
  if (camera.distortion.IsZero()) {
    // One pass: the frame shader encodes its own output, into a buffer in the frame's layout
    // where it can (one copy back) or a texture.
    if (const Impl::FrameValues* buffer = impl_->FrameValuesFor(camera.width, camera.height, /*clear=*/true)) {
      DrawLinearFrame(camera, proj_from_world, options, 1, 0, brightness);
      impl_->ReadFrameValues(*buffer, frame);
      return;
    }
    RenderTarget& target = impl_->ClearedTarget(GL_RGBA16, camera.width, camera.height);
    DrawLinearFrame(camera, proj_from_world, options, 1, target.color.id(), brightness);
    ReadTexture<uint16_t>(target.color, camera.width, camera.height, 3, GL_RGBA, GL_UNSIGNED_SHORT, &impl_->staging_16,
                          frame);
    return;
  }
  RenderTarget& target = impl_->ClearedTarget(GL_RGBA32F, camera.width, camera.height);
  DrawLinearFrame(camera, proj_from_world, options, 1, target.color.id(), std::nullopt);
  // The encoding samples the linear frame between texels where it pre-distorts for the
  // lens, so with filtering; the kept target goes back to nearest for its other uses.
  glTextureParameteri(target.color.id(), GL_TEXTURE_MIN_FILTER, GL_LINEAR);
  glTextureParameteri(target.color.id(), GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  EncodeTexture(target.color.id(), camera, brightness, options.response, frame);
  glTextureParameteri(target.color.id(), GL_TEXTURE_MIN_FILTER, GL_NEAREST);
  glTextureParameteri(target.color.id(), GL_TEXTURE_MAG_FILTER, GL_NEAREST);
}

Image16 ProjectorRenderer::EncodeFrame(const ImageF& linear, const PinholeCamera& camera, double brightness,
                                       const ProjectorResponse& response) {
  SL_CHECK(linear.width() == camera.width && linear.height() == camera.height && linear.channels() == 3);
  GlTexture source = UploadTexture(linear, GL_RGB32F, true, false);
  Image16 frame;
  impl_->pass_clock.StartFrame();
  EncodeTexture(source.id(), camera, brightness, response, &frame);
  return frame;
}

void ProjectorRenderer::EncodeTexture(unsigned source_texture, const PinholeCamera& camera, double brightness,
                                      const ProjectorResponse& response, Image16* frame) {
  const int w = camera.width, h = camera.height;
  const bool distorted = !camera.distortion.IsZero();
  if (distorted && impl_->remap_camera != camera) {
    // Each physical pixel shows what the ideal pinhole frame has where its ray goes.
    ImageF map(w, h, 2);
    PinholeCamera ideal = camera;
    ideal.distortion = LensDistortion();
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        const Vec3d ray = camera.Unproject(Vec2d(x + 0.5, y + 0.5));
        const Vec2d ideal_pixel = *ideal.Project(ray);
        map.at(x, y, 0) = static_cast<float>(ideal_pixel.x());
        map.at(x, y, 1) = static_cast<float>(h - ideal_pixel.y());  // GL window origin
      }
    }
    impl_->remap = UploadTexture(map, GL_RG32F, false, false);
    impl_->remap_camera = camera;
  }
  const GlTexture& remap = impl_->remap;
  // The pass writes every pixel: into the frame's buffer where it can (no clear), or a texture.
  const Impl::FrameValues* buffer = impl_->FrameValuesFor(w, h, /*clear=*/false);
  RenderTarget* encode_target = buffer != nullptr ? nullptr : &impl_->Target(GL_RGBA16, w, h);
  if (buffer != nullptr) {
    glNamedFramebufferParameteri(impl_->no_attachments.id(), GL_FRAMEBUFFER_DEFAULT_WIDTH, w);
    glNamedFramebufferParameteri(impl_->no_attachments.id(), GL_FRAMEBUFFER_DEFAULT_HEIGHT, h);
  }
  const GLuint framebuffer = buffer != nullptr ? impl_->no_attachments.id() : encode_target->framebuffer.id();
  const GlProgram& program = impl_->EncodeProgram(distorted, !response.lut.empty(), buffer != nullptr);
  program.Use();
  glProgramUniform2i(program.id(), program.Location("frame_size"), w, h);
  SetInt(program, "linear_frame", 0);
  SetFloat(program, "brightness", brightness);
  impl_->BindResponseLut(response, 1);
  SetResponse(program, response, 1);
  SetInt(program, "remap", 2);
  glBindTextureUnit(0, source_texture);
  glBindTextureUnit(2, distorted ? remap.id() : 0);
  glBindFramebuffer(GL_FRAMEBUFFER, framebuffer);
  glViewport(0, 0, w, h);
  glDisable(GL_DEPTH_TEST);
  impl_->pass_clock.Begin();
  glBindVertexArray(impl_->empty_vao.id());
  glDrawArrays(GL_TRIANGLES, 0, 3);
  impl_->pass_clock.End(&PassTimes::encoding_ms);
  glBindVertexArray(0);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  if (buffer != nullptr) {
    impl_->ReadFrameValues(*buffer, frame);
  } else {
    ReadTexture<uint16_t>(encode_target->color, w, h, 3, GL_RGBA, GL_UNSIGNED_SHORT, &impl_->staging_16, frame);
  }
}

bool ProjectorRenderer::LastFrameReusedPart() const { return impl_->last_frame_reused_part; }

unsigned ProjectorRenderer::LastFrameShadedLights() const { return impl_->last_frame_shaded_lights; }

PassTimes ProjectorRenderer::LastPassTimes() const { return impl_->pass_clock.times; }

double ProjectorRenderer::ShadowNormalOffset(size_t light, const Vec3d& point) const {
  const ShadowMap& map = impl_->shadow_maps.at(light);
  if (map.size == 0) return 0.0;
  double w = 0;  // the point's face's (the largest)
  for (const Mat4d& clip_from_world : map.clip_from_world) w = std::max(w, (clip_from_world * point.homogeneous()).w());
  return map.normal_offset_per_w * w;
}

int ProjectorRenderer::ShadowMapSize(size_t light) const { return impl_->shadow_maps.at(light).size; }

ShadowFilter ProjectorRenderer::shadow_filter() const { return impl_->shadow_filter; }

int ProjectorRenderer::ShadowMapFacesDrawn(size_t light) const {
  const ShadowMap& map = impl_->shadow_maps.at(light);
  return map.size > 0 ? map.faces_drawn : 0;
}

int ProjectorRenderer::ShadowMapFaces(size_t light) const {
  const ShadowMap& map = impl_->shadow_maps.at(light);
  return map.size > 0 ? static_cast<int>(map.clip_from_world.size()) : 0;
}

Mat4d ProjectorRenderer::ShadowClipFromWorld(size_t light, int face) const {
  return impl_->shadow_maps.at(light).clip_from_world.at(face);
}

ImageF ProjectorRenderer::RenderAlbedo(const PinholeCamera& camera, const Rigid3d& proj_from_world) {
  ImageF albedo;
  RenderAlbedo(camera, proj_from_world, &albedo);
  return albedo;
}

void ProjectorRenderer::RenderAlbedo(const PinholeCamera& camera, const Rigid3d& proj_from_world, ImageF* albedo) {
  const int w = camera.width, h = camera.height;
  double near = 0, far = 0;
  DepthRangeForBounds(proj_from_world, impl_->bounds, &near, &far);
  const GlCameraMatrices matrices = MakeGlCameraMatrices(camera, proj_from_world, near, far);
  impl_->pass_clock.StartFrame();
  RenderTarget& target = impl_->ClearedTarget(GL_RGBA32F, w, h, /*with_depth=*/true);
  glBindFramebuffer(GL_FRAMEBUFFER, target.framebuffer.id());
  glViewport(0, 0, w, h);
  glEnable(GL_DEPTH_TEST);
  impl_->pass_clock.Begin();
  impl_->DrawNearestSurfaces(proj_from_world.InverseOrigin(), [&](size_t m, const GpuGroup& g) {
    const GlProgram& program = impl_->AlbedoProgram(m, g.material_id);
    program.Use();
    SetMatrix(program, "clip_from_world", matrices.ClipFromWorld());
    impl_->BindMaterial(program, m, g.material_id, 0);
  });
  impl_->pass_clock.End(&PassTimes::geometry_ms);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
  ReadTexture<float>(target.color, w, h, 3, GL_RGBA, GL_FLOAT, &impl_->staging_float, albedo);
}

}  // namespace shaderlamps
