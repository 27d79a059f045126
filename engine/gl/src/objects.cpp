#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <cassert>
#include <initializer_list>
#include <mutex>
#include <type_traits>
#include <utility>

#include "gl_internal.hpp"

namespace atmo::gl {

void BufferTraits::destroy(unsigned n) { glDeleteBuffers(1, &n); }
void VertexArrayTraits::destroy(unsigned n) { glDeleteVertexArrays(1, &n); }
void TextureTraits::destroy(unsigned n) { glDeleteTextures(1, &n); }
void FramebufferTraits::destroy(unsigned n) { glDeleteFramebuffers(1, &n); }
void ProgramTraits::destroy(unsigned n) { glDeleteProgram(n); }
void ShaderTraits::destroy(unsigned n) { glDeleteShader(n); }
void QueryTraits::destroy(unsigned n) { glDeleteQueries(1, &n); }

namespace detail {

namespace {
// One lookup for every enum → GL mapping: (value, GL enum) pairs; unmatched gives @p none.
template <typename E>
GLenum lookup(E value, std::initializer_list<std::pair<std::type_identity_t<E>, GLenum>> table,
              GLenum none = GL_NONE) {
  for (const auto& [from, to] : table)
    if (from == value) return to;
  return none;
}
}  // namespace

GLenum internalFormat(Format format) {
  return lookup(format, {{Format::RGBA8, GL_RGBA8},     {Format::SRGB8_ALPHA8, GL_SRGB8_ALPHA8},
                         {Format::RGBA16F, GL_RGBA16F}, {Format::RGBA32F, GL_RGBA32F},
                         {Format::R32F, GL_R32F},       {Format::R16F, GL_R16F},
                         {Format::R8, GL_R8},           {Format::R16, GL_R16},
                         {Format::RG32F, GL_RG32F},     {Format::RG16F, GL_RG16F},
                         {Format::RG8, GL_RG8},         {Format::RG16UI, GL_RG16UI},
                         {Format::Depth32F, GL_DEPTH_COMPONENT32F}});
}

}  // namespace detail

int bytesPerTexel(Format format) {
  switch (format) {
    case Format::RGBA8:
    case Format::SRGB8_ALPHA8:
    case Format::R32F:
    case Format::RG16F:
    case Format::RG16UI:
    case Format::Depth32F:
      return 4;
    case Format::RGBA16F:
    case Format::RG32F:
      return 8;
    case Format::RGBA32F:
      return 16;
    case Format::R16F:
    case Format::R16:
    case Format::RG8:
      return 2;
    case Format::R8:
      return 1;
  }
  return 4;
}

namespace detail {

GLenum primitive(Primitive p) {
  return lookup(p, {{Primitive::Triangles, GL_TRIANGLES}, {Primitive::Lines, GL_LINES},
                    {Primitive::TriangleStrip, GL_TRIANGLE_STRIP},
                    {Primitive::LineStrip, GL_LINE_STRIP}, {Primitive::Points, GL_POINTS}});
}

GLenum filter(Filter f) {
  return lookup(f, {{Filter::Nearest, GL_NEAREST}, {Filter::Linear, GL_LINEAR},
                    {Filter::LinearMipmapLinear, GL_LINEAR_MIPMAP_LINEAR}}, GL_LINEAR);
}

}  // namespace detail

// ---- Buffer ----

Buffer Buffer::create(std::size_t sizeBytes, const void* data, bool dynamic) {
  assert(sizeBytes > 0);
  GLuint n = 0;
  glCreateBuffers(1, &n);
  glNamedBufferStorage(n, GLsizeiptr(sizeBytes), data, dynamic ? GL_DYNAMIC_STORAGE_BIT : 0);
  Buffer b;
  b.object_ = Object<BufferTraits>(n);
  b.size_ = sizeBytes;
  return b;
}

void Buffer::update(std::size_t offsetBytes, std::size_t sizeBytes, const void* data) {
  assert(offsetBytes + sizeBytes <= size_);
  glNamedBufferSubData(object_.name(), GLintptr(offsetBytes), GLsizeiptr(sizeBytes), data);
}

void Buffer::bindUniform(unsigned binding) const {
  glBindBufferBase(GL_UNIFORM_BUFFER, binding, object_.name());
}

// ---- VertexArray ----

VertexArray VertexArray::create() {
  VertexArray v;
  v.object_ = Object<VertexArrayTraits>(detail::newName(glCreateVertexArrays));
  return v;
}

void VertexArray::setVertexBuffer(unsigned binding, const Buffer& buffer, std::size_t strideBytes,
                                  std::size_t offsetBytes) {
  glVertexArrayVertexBuffer(object_.name(), binding, buffer.name(), GLintptr(offsetBytes),
                            GLsizei(strideBytes));
}

void VertexArray::setFloatAttribute(unsigned location, unsigned binding, int components,
                                    std::size_t offsetBytes) {
  glEnableVertexArrayAttrib(object_.name(), location);
  glVertexArrayAttribFormat(object_.name(), location, components, GL_FLOAT, GL_FALSE,
                            GLuint(offsetBytes));
  glVertexArrayAttribBinding(object_.name(), location, binding);
}

void VertexArray::setIndexBuffer(const Buffer& buffer) {
  glVertexArrayElementBuffer(object_.name(), buffer.name());
}

void VertexArray::draw(Primitive p, int first, int count) const {
  glBindVertexArray(object_.name());
  glDrawArrays(detail::primitive(p), first, count);
}

void VertexArray::multiDraw(Primitive p, const std::vector<int>& firsts,
                            const std::vector<int>& counts) const {
  if (firsts.empty()) return;
  glBindVertexArray(object_.name());
  glMultiDrawArrays(detail::primitive(p), firsts.data(), counts.data(), GLsizei(firsts.size()));
}

void VertexArray::drawIndexed(Primitive p, int count, std::size_t firstIndex) const {
  glBindVertexArray(object_.name());
  // The offset into the bound element buffer is passed as a pointer by GL's API.
  glDrawElements(detail::primitive(p), count, GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(firstIndex * sizeof(std::uint32_t)));
}

// ---- Texture ----

Texture Texture::allocate(unsigned target, int dimensions, Format format, int width, int height,
                          int depth, int levels) {
  Texture t;
  GLuint n = 0;
  glCreateTextures(target, 1, &n);
  t.object_ = Object<TextureTraits>(n);
  t.dimensions_ = dimensions;
  t.width_ = width;
  t.height_ = height;
  t.depth_ = depth;
  t.format_ = format;
  const GLenum internal = detail::internalFormat(format);
  if (dimensions == 1)
    glTextureStorage1D(n, levels, internal, width);
  else if (dimensions == 2)
    glTextureStorage2D(n, levels, internal, width, height);
  else
    glTextureStorage3D(n, levels, internal, width, height, depth);
  t.setFilter(Filter::Linear, Filter::Linear);
  t.setWrap(Wrap::ClampToEdge);
  return t;
}

Texture Texture::create1D(Format format, int width) {
  return allocate(GL_TEXTURE_1D, 1, format, width, 1, 1, 1);
}

Texture Texture::create2D(Format format, int width, int height, int levels) {
  return allocate(GL_TEXTURE_2D, 2, format, width, height, 1, levels);
}

Texture Texture::create3D(Format format, int width, int height, int depth) {
  return allocate(GL_TEXTURE_3D, 3, format, width, height, depth, 1);
}

Texture Texture::create2DArray(Format format, int width, int height, int layers) {
  return allocate(GL_TEXTURE_2D_ARRAY, 3, format, width, height, layers, 1);
}

void Texture::subImage(unsigned layout, unsigned type, const void* texels, int alignment) {
  glPixelStorei(GL_UNPACK_ALIGNMENT, alignment);
  if (dimensions_ == 1)
    glTextureSubImage1D(object_.name(), 0, 0, width_, layout, type, texels);
  else if (dimensions_ == 2)
    glTextureSubImage2D(object_.name(), 0, 0, 0, width_, height_, layout, type, texels);
  else
    glTextureSubImage3D(object_.name(), 0, 0, 0, 0, width_, height_, depth_, layout, type, texels);
}

namespace {
constexpr GLenum kLayouts[] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};
}  // namespace

void Texture::uploadFloat(std::span<const float> texels, int components) {
  assert(components >= 1 && components <= 4);
  assert(texels.size() == std::size_t(width_) * std::size_t(height_) * std::size_t(depth_) *
                              std::size_t(components));
  subImage(kLayouts[components - 1], GL_FLOAT, texels.data(), 4);
}

void Texture::uploadFloatLayers(int z0, int count, std::span<const float> texels,
                                int components) {
  assert(dimensions_ == 3 && components >= 1 && components <= 4);
  assert(z0 >= 0 && count >= 0 && z0 + count <= depth_);
  assert(texels.size() == std::size_t(width_) * std::size_t(height_) * std::size_t(count) *
                              std::size_t(components));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage3D(object_.name(), 0, 0, 0, z0, width_, height_, count,
                      kLayouts[components - 1], GL_FLOAT, texels.data());
}

void Texture::uploadUnorm8(std::span<const std::uint8_t> texels) {
  assert(format_ == Format::R8 || format_ == Format::R16F);  // 0..255 read as 0..1
  assert(texels.size() == std::size_t(width_) * std::size_t(height_) * std::size_t(depth_));
  subImage(GL_RED, GL_UNSIGNED_BYTE, texels.data(), 1);
}

void Texture::uploadFloatBox(int x, int y, int z, int w, int h, int d,
                             std::span<const float> texels) {
  assert(dimensions_ == 3 && x >= 0 && y >= 0 && z >= 0 && x + w <= width_ && y + h <= height_ &&
         z + d <= depth_);
  assert(texels.size() == std::size_t(w) * std::size_t(h) * std::size_t(d));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  glTextureSubImage3D(object_.name(), 0, x, y, z, w, h, d, GL_RED, GL_FLOAT, texels.data());
}

void Texture::uploadUnorm8Box(int x, int y, int z, int w, int h, int d,
                              std::span<const std::uint8_t> texels) {
  assert(dimensions_ == 3 && x >= 0 && y >= 0 && z >= 0 && x + w <= width_ && y + h <= height_ &&
         z + d <= depth_);
  assert(texels.size() == std::size_t(w) * std::size_t(h) * std::size_t(d));
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTextureSubImage3D(object_.name(), 0, x, y, z, w, h, d, GL_RED, GL_UNSIGNED_BYTE, texels.data());
}

std::size_t Texture::bytes() const {
  return std::size_t(width_) * std::size_t(height_) * std::size_t(depth_) *
         std::size_t(bytesPerTexel(format_));
}

void Texture::uploadUint16(std::span<const std::uint16_t> texels) {
  assert(format_ == Format::RG16UI);
  assert(texels.size() == std::size_t(width_) * std::size_t(height_) * std::size_t(depth_) * 2u);
  subImage(GL_RG_INTEGER, GL_UNSIGNED_SHORT, texels.data(), 2);
}

void Texture::copyBoxFrom(const Texture& source, int sx, int sy, int sz, int x, int y, int z, int w,
                          int h, int d) {
  assert(source.format_ == format_ && source.dimensions_ == 3 && dimensions_ == 3);
  assert(x >= 0 && y >= 0 && z >= 0 && x + w <= width_ && y + h <= height_ && z + d <= depth_);
  glCopyImageSubData(source.object_.name(), GL_TEXTURE_3D, 0, sx, sy, sz, object_.name(), GL_TEXTURE_3D,
                     0, x, y, z, w, h, d);
}

void Texture::uploadUint16Box(int x, int y, int z, int w, int h, int d,
                              std::span<const std::uint16_t> all, int fullW, int fullH) {
  assert(format_ == Format::RG16UI && dimensions_ == 3);
  assert(x >= 0 && y >= 0 && z >= 0 && x + w <= width_ && y + h <= height_ && z + d <= depth_);
  assert(all.size() >= std::size_t(fullW) * std::size_t(fullH) * std::size_t(z + d) * 2u);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, fullW);
  glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, fullH);
  const std::size_t first = ((std::size_t(z) * std::size_t(fullH) + std::size_t(y)) * std::size_t(fullW) + std::size_t(x)) * 2u;
  glTextureSubImage3D(object_.name(), 0, x, y, z, w, h, d, GL_RG_INTEGER, GL_UNSIGNED_SHORT, all.data() + first);
  glPixelStorei(GL_UNPACK_ROW_LENGTH, 0);
  glPixelStorei(GL_UNPACK_IMAGE_HEIGHT, 0);
}

void Texture::uploadRgba8(std::span<const std::uint8_t> texels) {
  assert(texels.size() == std::size_t(width_) * std::size_t(height_) * std::size_t(depth_) * 4u);
  subImage(GL_RGBA, GL_UNSIGNED_BYTE, texels.data(), 1);
}

void Texture::setFilter(Filter minFilter, Filter magFilter) {
  glTextureParameteri(object_.name(), GL_TEXTURE_MIN_FILTER, GLint(detail::filter(minFilter)));
  glTextureParameteri(object_.name(), GL_TEXTURE_MAG_FILTER,
                      magFilter == Filter::Nearest ? GL_NEAREST : GL_LINEAR);
}

void Texture::setWrap(Wrap wrap) {
  const GLint w = wrap == Wrap::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE;
  glTextureParameteri(object_.name(), GL_TEXTURE_WRAP_S, w);
  glTextureParameteri(object_.name(), GL_TEXTURE_WRAP_T, w);
  glTextureParameteri(object_.name(), GL_TEXTURE_WRAP_R, w);
}

void Texture::setWrapS(Wrap wrap) {
  glTextureParameteri(object_.name(), GL_TEXTURE_WRAP_S,
                      wrap == Wrap::Repeat ? GL_REPEAT : GL_CLAMP_TO_EDGE);
}

void Texture::generateMipmaps() { glGenerateTextureMipmap(object_.name()); }

float Texture::setAnisotropy(float maxRatio) {
  if (!GLAD_GL_ARB_texture_filter_anisotropic && !GLAD_GL_EXT_texture_filter_anisotropic)
    return 1.0f;
  float limit = 1.0f;
  glGetFloatv(GL_MAX_TEXTURE_MAX_ANISOTROPY, &limit);
  const float ratio = std::clamp(maxRatio, 1.0f, limit);
  glTextureParameterf(object_.name(), GL_TEXTURE_MAX_ANISOTROPY, ratio);
  return ratio;
}

namespace {
// Every read back waits for all earlier commands first. GL promises that a read sees them, but
// Mesa 22.3's llvmpipe (this project's CI renderer) broke that promise for glGetTextureImage: a
// G-buffer drawn, sampled by the present pass, then read, came back as the frame before's
// (tests/scene/test_terrain_render.cpp, "a texture read back holds this frame's pixels"). A
// read waits for the GL anyway, so the finish costs it nothing it did not already wait for.
void finishBeforeRead() { glFinish(); }
}  // namespace

std::vector<float> Texture::readRgbaFloat() const {
  std::vector<float> out(std::size_t(width_) * std::size_t(height_) * std::size_t(depth_) * 4u);
  finishBeforeRead();
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureImage(object_.name(), 0, GL_RGBA, GL_FLOAT, GLsizei(out.size() * sizeof(float)),
                    out.data());
  return out;
}

std::vector<float> Texture::readDepth() const {
  std::vector<float> out(std::size_t(width_) * std::size_t(height_) * std::size_t(depth_));
  finishBeforeRead();
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureImage(object_.name(), 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                    GLsizei(out.size() * sizeof(float)), out.data());
  return out;
}

void Texture::bind(unsigned unit) const { glBindTextureUnit(unit, object_.name()); }

// ---- Framebuffer ----

Framebuffer Framebuffer::create() {
  Framebuffer f;
  f.object_ = Object<FramebufferTraits>(detail::newName(glCreateFramebuffers));
  return f;
}

void Framebuffer::attachColor(unsigned index, const Texture& texture) {
  glNamedFramebufferTexture(object_.name(), GL_COLOR_ATTACHMENT0 + index, texture.name(), 0);
}

void Framebuffer::attachColorLayer(unsigned index, const Texture& texture, int layer) {
  glNamedFramebufferTextureLayer(object_.name(), GL_COLOR_ATTACHMENT0 + index, texture.name(), 0,
                                 layer);
}

void Framebuffer::attachDepth(const Texture& texture) {
  glNamedFramebufferTexture(object_.name(), GL_DEPTH_ATTACHMENT, texture.name(), 0);
}

Status Framebuffer::finalize(unsigned colorCount) {
  GLenum buffers[8];
  assert(colorCount <= 8);
  for (unsigned i = 0; i < colorCount; ++i) buffers[i] = GL_COLOR_ATTACHMENT0 + i;
  glNamedFramebufferDrawBuffers(object_.name(), GLsizei(colorCount), buffers);
  const GLenum status = glCheckNamedFramebufferStatus(object_.name(), GL_DRAW_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE)
    return makeError(fmt::format("framebuffer incomplete (status 0x{:04x})", status));
  return Ok{};
}

void Framebuffer::bind(int width, int height) const {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, object_.name());
  glViewport(0, 0, width, height);
}

void Framebuffer::clearColor(unsigned index, const glm::vec4& value) const {
  glClearNamedFramebufferfv(object_.name(), GL_COLOR, GLint(index), &value.x);
}

void Framebuffer::clearDepth(float value) const {
  glClearNamedFramebufferfv(object_.name(), GL_DEPTH, 0, &value);
}

namespace {
io::Image readBound(int width, int height) {
  io::Image image(width, height);
  finishBeforeRead();
  glPixelStorei(GL_PACK_ALIGNMENT, 1);
  glReadPixels(0, 0, width, height, GL_RGBA, GL_UNSIGNED_BYTE, image.rgba.data());
  // GL's rows run bottom to top; images here run top to bottom.
  const std::size_t row = std::size_t(width) * 4u;
  for (int y = 0; y < height / 2; ++y)
    std::swap_ranges(image.rgba.begin() + std::ptrdiff_t(std::size_t(y) * row),
                     image.rgba.begin() + std::ptrdiff_t(std::size_t(y + 1) * row),
                     image.rgba.begin() + std::ptrdiff_t(std::size_t(height - 1 - y) * row));
  return image;
}
}  // namespace

io::Image Framebuffer::readRgba8(unsigned index, int width, int height) const {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, object_.name());
  glNamedFramebufferReadBuffer(object_.name(), GL_COLOR_ATTACHMENT0 + index);
  return readBound(width, height);
}

void Framebuffer::blitToDefault(int width, int height, int toWidth, int toHeight) const {
  glNamedFramebufferReadBuffer(object_.name(), GL_COLOR_ATTACHMENT0);
  if (toWidth <= 0) toWidth = width;
  if (toHeight <= 0) toHeight = height;
  const bool same = toWidth == width && toHeight == height;
  glBlitNamedFramebuffer(object_.name(), 0, 0, 0, width, height, 0, 0, toWidth, toHeight,
                         GL_COLOR_BUFFER_BIT, same ? GL_NEAREST : GL_LINEAR);
}

void bindDefaultFramebuffer(int width, int height) {
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glViewport(0, 0, width, height);
}

io::Image readDefaultFramebuffer(int width, int height) {
  glBindFramebuffer(GL_READ_FRAMEBUFFER, 0);
  glReadBuffer(GL_BACK);
  return readBound(width, height);
}

// ---- Program ----

void Program::use() const { glUseProgram(object_.name()); }

namespace {
std::mutex unknownMutex;
std::vector<std::string> unknownNames;
#ifdef NDEBUG
bool unknownFatal = false;
#else
bool unknownFatal = true;
#endif
}  // namespace

bool setUnknownUniformsFatal(bool fatal) {
  std::lock_guard lock(unknownMutex);
  return std::exchange(unknownFatal, fatal);
}

std::vector<std::string> unknownUniforms() {
  std::lock_guard lock(unknownMutex);
  return unknownNames;
}

int Program::location(const std::string& uniform) {
  auto it = locations_.find(uniform);
  if (it != locations_.end()) return it->second;
  const int loc = glGetUniformLocation(object_.name(), uniform.c_str());
  locations_.emplace(uniform, loc);
  if (loc < 0 && !declared_.count(uniform)) {
    spdlog::error("GL program {}: uniform '{}' is not declared by any of its shaders",
                  object_.name(), uniform);
    std::lock_guard lock(unknownMutex);
    unknownNames.push_back(uniform);
    if (unknownFatal) {
      assert(!"a uniform set by name is not declared by the program's shaders");
    }
  }
  return loc;
}

void Program::set(const std::string& u, int v) {
  glProgramUniform1i(object_.name(), location(u), v);
}
void Program::set(const std::string& u, const glm::ivec3& v) {
  glProgramUniform3iv(object_.name(), location(u), 1, &v.x);
}
void Program::set(const std::string& u, float v) {
  glProgramUniform1f(object_.name(), location(u), v);
}
void Program::set(const std::string& u, const glm::vec2& v) {
  glProgramUniform2fv(object_.name(), location(u), 1, &v.x);
}
void Program::set(const std::string& u, const glm::vec3& v) {
  glProgramUniform3fv(object_.name(), location(u), 1, &v.x);
}
void Program::set(const std::string& u, const glm::vec4& v) {
  glProgramUniform4fv(object_.name(), location(u), 1, &v.x);
}
void Program::set(const std::string& u, const glm::mat3& v) {
  glProgramUniformMatrix3fv(object_.name(), location(u), 1, GL_FALSE, &v[0][0]);
}
void Program::set(const std::string& u, const glm::mat4& v) {
  glProgramUniformMatrix4fv(object_.name(), location(u), 1, GL_FALSE, &v[0][0]);
}

}  // namespace atmo::gl
