#include <fmt/format.h>
#include <algorithm>
#include <cassert>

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

GLenum internalFormat(Format format) {
  switch (format) {
    case Format::RGBA8:
      return GL_RGBA8;
    case Format::SRGB8_ALPHA8:
      return GL_SRGB8_ALPHA8;
    case Format::RGBA16F:
      return GL_RGBA16F;
    case Format::RGBA32F:
      return GL_RGBA32F;
    case Format::R32F:
      return GL_R32F;
    case Format::R16F:
      return GL_R16F;
    case Format::R8:
      return GL_R8;
    case Format::R16:
      return GL_R16;
    case Format::RG32F:
      return GL_RG32F;
    case Format::RG16F:
      return GL_RG16F;
    case Format::RG8:
      return GL_RG8;
    case Format::RG16UI:
      return GL_RG16UI;
    case Format::Depth32F:
      return GL_DEPTH_COMPONENT32F;
  }
  return GL_NONE;
}

GLenum primitive(Primitive p) {
  switch (p) {
    case Primitive::Triangles:
      return GL_TRIANGLES;
    case Primitive::TriangleStrip:
      return GL_TRIANGLE_STRIP;
    case Primitive::Lines:
      return GL_LINES;
    case Primitive::LineStrip:
      return GL_LINE_STRIP;
    case Primitive::Points:
      return GL_POINTS;
  }
  return GL_NONE;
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

// ---- VertexArray ----

VertexArray VertexArray::create() {
  GLuint n = 0;
  glCreateVertexArrays(1, &n);
  VertexArray v;
  v.object_ = Object<VertexArrayTraits>(n);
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

void VertexArray::drawIndexed(Primitive p, int count, std::size_t firstIndex) const {
  glBindVertexArray(object_.name());
  // The offset into the bound element buffer is passed as a pointer by GL's API.
  glDrawElements(detail::primitive(p), count, GL_UNSIGNED_INT,
                 reinterpret_cast<const void*>(firstIndex * sizeof(std::uint32_t)));
}

// ---- Texture ----

Texture Texture::create1D(Format format, int width) {
  Texture t;
  GLuint n = 0;
  glCreateTextures(GL_TEXTURE_1D, 1, &n);
  t.object_ = Object<TextureTraits>(n);
  t.dimensions_ = 1;
  t.width_ = width;
  t.height_ = t.depth_ = 1;
  t.format_ = format;
  glTextureStorage1D(n, 1, detail::internalFormat(format), width);
  t.setFilter(Filter::Linear, Filter::Linear);
  t.setWrap(Wrap::ClampToEdge);
  return t;
}

Texture Texture::create2D(Format format, int width, int height, int levels) {
  Texture t;
  GLuint n = 0;
  glCreateTextures(GL_TEXTURE_2D, 1, &n);
  t.object_ = Object<TextureTraits>(n);
  t.dimensions_ = 2;
  t.width_ = width;
  t.height_ = height;
  t.depth_ = 1;
  t.format_ = format;
  glTextureStorage2D(n, levels, detail::internalFormat(format), width, height);
  t.setFilter(Filter::Linear, Filter::Linear);
  t.setWrap(Wrap::ClampToEdge);
  return t;
}

Texture Texture::create3D(Format format, int width, int height, int depth) {
  Texture t;
  GLuint n = 0;
  glCreateTextures(GL_TEXTURE_3D, 1, &n);
  t.object_ = Object<TextureTraits>(n);
  t.dimensions_ = 3;
  t.width_ = width;
  t.height_ = height;
  t.depth_ = depth;
  t.format_ = format;
  glTextureStorage3D(n, 1, detail::internalFormat(format), width, height, depth);
  t.setFilter(Filter::Linear, Filter::Linear);
  t.setWrap(Wrap::ClampToEdge);
  return t;
}

void Texture::uploadFloat(std::span<const float> texels, int components) {
  assert(components >= 1 && components <= 4);
  assert(texels.size() == std::size_t(width_) * std::size_t(height_) * std::size_t(depth_) *
                              std::size_t(components));
  static constexpr GLenum kLayouts[] = {GL_RED, GL_RG, GL_RGB, GL_RGBA};
  const GLenum layout = kLayouts[components - 1];
  glPixelStorei(GL_UNPACK_ALIGNMENT, 4);
  if (dimensions_ == 1)
    glTextureSubImage1D(object_.name(), 0, 0, width_, layout, GL_FLOAT, texels.data());
  else if (dimensions_ == 2)
    glTextureSubImage2D(object_.name(), 0, 0, 0, width_, height_, layout, GL_FLOAT, texels.data());
  else
    glTextureSubImage3D(object_.name(), 0, 0, 0, 0, width_, height_, depth_, layout, GL_FLOAT,
                        texels.data());
}

void Texture::uploadUint16(std::span<const std::uint16_t> texels) {
  assert(format_ == Format::RG16UI);
  assert(texels.size() == std::size_t(width_) * std::size_t(height_) * std::size_t(depth_) * 2u);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 2);
  if (dimensions_ == 1)
    glTextureSubImage1D(object_.name(), 0, 0, width_, GL_RG_INTEGER, GL_UNSIGNED_SHORT,
                        texels.data());
  else if (dimensions_ == 2)
    glTextureSubImage2D(object_.name(), 0, 0, 0, width_, height_, GL_RG_INTEGER,
                        GL_UNSIGNED_SHORT, texels.data());
  else
    glTextureSubImage3D(object_.name(), 0, 0, 0, 0, width_, height_, depth_, GL_RG_INTEGER,
                        GL_UNSIGNED_SHORT, texels.data());
}

void Texture::uploadRgba8(std::span<const std::uint8_t> texels) {
  assert(texels.size() == std::size_t(width_) * std::size_t(height_) * std::size_t(depth_) * 4u);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  if (dimensions_ == 1)
    glTextureSubImage1D(object_.name(), 0, 0, width_, GL_RGBA, GL_UNSIGNED_BYTE, texels.data());
  else if (dimensions_ == 2)
    glTextureSubImage2D(object_.name(), 0, 0, 0, width_, height_, GL_RGBA, GL_UNSIGNED_BYTE,
                        texels.data());
  else
    glTextureSubImage3D(object_.name(), 0, 0, 0, 0, width_, height_, depth_, GL_RGBA,
                        GL_UNSIGNED_BYTE, texels.data());
}

void Texture::setFilter(Filter minFilter, Filter magFilter) {
  auto toGl = [](Filter f) -> GLint {
    switch (f) {
      case Filter::Nearest:
        return GL_NEAREST;
      case Filter::Linear:
        return GL_LINEAR;
      case Filter::LinearMipmapLinear:
        return GL_LINEAR_MIPMAP_LINEAR;
    }
    return GL_LINEAR;
  };
  glTextureParameteri(object_.name(), GL_TEXTURE_MIN_FILTER, toGl(minFilter));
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

std::vector<float> Texture::readRgbaFloat() const {
  std::vector<float> out(std::size_t(width_) * std::size_t(height_) * std::size_t(depth_) * 4u);
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureImage(object_.name(), 0, GL_RGBA, GL_FLOAT, GLsizei(out.size() * sizeof(float)),
                    out.data());
  return out;
}

std::vector<float> Texture::readDepth() const {
  std::vector<float> out(std::size_t(width_) * std::size_t(height_) * std::size_t(depth_));
  glPixelStorei(GL_PACK_ALIGNMENT, 4);
  glGetTextureImage(object_.name(), 0, GL_DEPTH_COMPONENT, GL_FLOAT,
                    GLsizei(out.size() * sizeof(float)), out.data());
  return out;
}

void Texture::bind(unsigned unit) const { glBindTextureUnit(unit, object_.name()); }

// ---- Framebuffer ----

Framebuffer Framebuffer::create() {
  GLuint n = 0;
  glCreateFramebuffers(1, &n);
  Framebuffer f;
  f.object_ = Object<FramebufferTraits>(n);
  return f;
}

void Framebuffer::attachColor(unsigned index, const Texture& texture) {
  glNamedFramebufferTexture(object_.name(), GL_COLOR_ATTACHMENT0 + index, texture.name(), 0);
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

int Program::location(const std::string& uniform) {
  auto it = locations_.find(uniform);
  if (it != locations_.end()) return it->second;
  const int loc = glGetUniformLocation(object_.name(), uniform.c_str());
  locations_.emplace(uniform, loc);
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
