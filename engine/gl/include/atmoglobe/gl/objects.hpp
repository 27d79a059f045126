#pragma once
/** @file
 * One GL object, one move-only RAII class (docs/ARCHITECTURE.md, convention 3): copy deleted, move zeroes the
 * name, destructor deletes; objects are created with GL 4.5 DSA (glCreate*). No GL header and no
 * bare GLuint leaves this module: callers use the enums and methods below.
 */
#include <cstddef>
#include <cstdint>
#include <span>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include <glm/mat3x3.hpp>
#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/io/image.hpp"

namespace atmo::gl {

/** @brief Owns one GL object name; Traits::destroy(name) deletes it. */
template <typename Traits>
class Object {
 public:
  Object() = default;
  explicit Object(unsigned name) : name_(name) {}
  ~Object() { reset(); }
  Object(const Object&) = delete;
  Object& operator=(const Object&) = delete;
  Object(Object&& other) noexcept : name_(other.name_) { other.name_ = 0; }
  Object& operator=(Object&& other) noexcept {
    if (this != &other) {
      reset();
      name_ = other.name_;
      other.name_ = 0;
    }
    return *this;
  }
  /** @brief The GL name; only engine/gl code should need it. */
  unsigned name() const { return name_; }
  explicit operator bool() const { return name_ != 0; }
  void reset() {
    if (name_ != 0) Traits::destroy(name_);
    name_ = 0;
  }

 private:
  unsigned name_ = 0;
};

struct BufferTraits {
  static void destroy(unsigned);
};
struct VertexArrayTraits {
  static void destroy(unsigned);
};
struct TextureTraits {
  static void destroy(unsigned);
};
struct FramebufferTraits {
  static void destroy(unsigned);
};
struct ProgramTraits {
  static void destroy(unsigned);
};
struct ShaderTraits {
  static void destroy(unsigned);
};
struct QueryTraits {
  static void destroy(unsigned);
};

/** @brief Pixel formats used by the engine (sized internal formats). */
enum class Format {
  RGBA8,
  SRGB8_ALPHA8,
  RGBA16F,
  RGBA32F,
  R32F,
  R16F,
  R8,
  R16,
  RG32F,
  RG16F,
  RG8,
  RG16UI,  ///< unsigned integers, read with texelFetch from a usampler
  Depth32F
};
/** @brief Bytes a texel of @p format takes in memory (GPU memory accounting). */
int bytesPerTexel(Format format);
/** @brief Texture minification/magnification filter. */
enum class Filter { Nearest, Linear, LinearMipmapLinear };
/** @brief Texture wrap mode. */
enum class Wrap { ClampToEdge, Repeat };

/** @brief A GPU buffer with immutable storage. */
class Buffer {
 public:
  /** @brief Allocates @p sizeBytes, optionally filled from @p data; dynamic allows update(). */
  static Buffer create(std::size_t sizeBytes, const void* data = nullptr, bool dynamic = false);
  /** @brief Overwrites bytes starting at @p offsetBytes (the buffer must be dynamic). */
  void update(std::size_t offsetBytes, std::size_t sizeBytes, const void* data);
  /** @brief Binds the whole buffer as the uniform block at binding point @p binding. */
  void bindUniform(unsigned binding) const;
  std::size_t sizeBytes() const { return size_; }
  unsigned name() const { return object_.name(); }

 private:
  Object<BufferTraits> object_;
  std::size_t size_ = 0;
};

/** @brief Primitive kinds for draws. */
enum class Primitive { Triangles, TriangleStrip, Lines, LineStrip, Points };

/** @brief A vertex array: attribute layout plus the buffers it reads. */
class VertexArray {
 public:
  static VertexArray create();
  /** @brief Binds @p buffer at binding point @p binding with a byte stride per vertex. */
  void setVertexBuffer(unsigned binding, const Buffer& buffer, std::size_t strideBytes,
                       std::size_t offsetBytes = 0);
  /** @brief Attribute @p location: @p components floats at @p offsetBytes in @p binding. */
  void setFloatAttribute(unsigned location, unsigned binding, int components,
                         std::size_t offsetBytes);
  /** @brief Uses @p buffer (uint32 indices) for indexed draws. */
  void setIndexBuffer(const Buffer& buffer);
  /** @brief Draws @p count vertices starting at @p first. */
  void draw(Primitive primitive, int first, int count) const;
  /** @brief One draw of several vertex ranges: range i is @p counts[i] vertices from
   * @p firsts[i] (glMultiDrawArrays). */
  void multiDraw(Primitive primitive, const std::vector<int>& firsts,
                 const std::vector<int>& counts) const;
  /** @brief Draws @p count uint32 indices starting at index @p firstIndex. */
  void drawIndexed(Primitive primitive, int count, std::size_t firstIndex = 0) const;

 private:
  Object<VertexArrayTraits> object_;
};

/** @brief A 1D, 2D or 3D texture with immutable storage. */
class Texture {
 public:
  static Texture create1D(Format format, int width);
  static Texture create2D(Format format, int width, int height, int levels = 1);
  static Texture create3D(Format format, int width, int height, int depth);
  /** @brief @p layers 2D images of one size, sampled as a sampler2DArray (depth() = layers). */
  static Texture create2DArray(Format format, int width, int height, int layers);

  /** @brief Uploads float texels (RGBA, RG or R matching the format) to level 0. */
  void uploadFloat(std::span<const float> texels, int components);
  /** @brief Uploads @p count layers of a 3D texture from layer @p z0 (float texels, R, RG,
   * RGB or RGBA): an upload in slabs, a bounded number of bytes at a time. */
  void uploadFloatLayers(int z0, int count, std::span<const float> texels, int components);
  /** @brief Uploads 8-bit one-channel texels, read as 0..1 (an R8 or R16F texture), to level 0. */
  void uploadUnorm8(std::span<const std::uint8_t> texels);
  /** @brief A box of a 3D texture: @p w × @p h × @p d texels from (@p x, @p y, @p z), one
   * component a texel, as floats (converted by the GL to the texture's format) or bytes
   * (0..255 read as 0..1). */
  void uploadFloatBox(int x, int y, int z, int w, int h, int d, std::span<const float> texels);
  void uploadUnorm8Box(int x, int y, int z, int w, int h, int d, std::span<const std::uint8_t> texels);
  /** @brief Bytes of level 0 (width × height × depth × bytesPerTexel). */
  std::size_t bytes() const;
  /** @brief Uploads unsigned integer RG texels (an RG16UI texture) to level 0. */
  void uploadUint16(std::span<const std::uint16_t> texels);
  /** @brief Copies the box at (@p sx, @p sy, @p sz) of @p source, @p w × @p h × @p d texels of
   * the same format, to (@p x, @p y, @p z) here, on the GPU (glCopyImageSubData). */
  void copyBoxFrom(const Texture& source, int sx, int sy, int sz, int x, int y, int z, int w, int h, int d);
  /** @brief RG16UI texels of the box at (x, y, z) of size w × h × d, read out of @p all, a
   * whole fullW × fullH × depth set of them (two a texel, x fastest). */
  void uploadUint16Box(int x, int y, int z, int w, int h, int d, std::span<const std::uint16_t> all,
                       int fullW, int fullH);
  /** @brief Uploads 8-bit RGBA texels to level 0 (rows bottom to top as GL expects). */
  void uploadRgba8(std::span<const std::uint8_t> texels);
  void setFilter(Filter minFilter, Filter magFilter);
  void setWrap(Wrap wrap);
  /** @brief Wrap mode of the first (s, x) coordinate only. */
  void setWrapS(Wrap wrap);
  void generateMipmaps();
  /** @brief Anisotropic filtering up to @p maxRatio where the driver has it; returns the ratio set. */
  float setAnisotropy(float maxRatio);
  /** @brief Reads level 0 back as RGBA floats (rows bottom to top, as GL stores them). */
  std::vector<float> readRgbaFloat() const;
  /** @brief Reads a depth texture back, one float per texel. */
  std::vector<float> readDepth() const;
  /** @brief Binds to texture unit @p unit for sampling. */
  void bind(unsigned unit) const;

  int width() const { return width_; }
  int height() const { return height_; }
  int depth() const { return depth_; }
  Format format() const { return format_; }
  /** @brief Deletes the texture. */
  void reset() { object_.reset(); }
  unsigned name() const { return object_.name(); }

 private:
  // Uploads the whole of level 0 from @p texels (GL's pixel @p layout and @p type).
  void subImage(unsigned layout, unsigned type, const void* texels, int alignment);
  // Creates the texture with immutable storage (1, 2 or 3 dimensions), linear and clamped.
  static Texture allocate(unsigned target, int dimensions, Format format, int width, int height,
                          int depth, int levels);
  Object<TextureTraits> object_;
  int dimensions_ = 0;
  int width_ = 0, height_ = 0, depth_ = 0;
  Format format_ = Format::RGBA8;
};

/** @brief An offscreen framebuffer with colour attachments and an optional depth texture. */
class Framebuffer {
 public:
  static Framebuffer create();
  /** @brief Attaches level 0 of @p texture as colour attachment @p index. */
  void attachColor(unsigned index, const Texture& texture);
  /** @brief Attaches layer @p layer of a 2D array texture as colour attachment @p index. */
  void attachColorLayer(unsigned index, const Texture& texture, int layer);
  void attachDepth(const Texture& texture);
  /** @brief Selects colour attachments 0..count-1 as draw buffers and checks completeness. */
  Status finalize(unsigned colorCount);
  /** @brief Binds for drawing and sets the viewport to @p width × @p height. */
  void bind(int width, int height) const;
  void clearColor(unsigned index, const glm::vec4& value) const;
  /** @brief Clears depth (reversed-Z: 0 is infinitely far). */
  void clearDepth(float value) const;
  /** @brief Reads colour attachment @p index (RGBA8) into a top-row-first image. */
  io::Image readRgba8(unsigned index, int width, int height) const;
  /** @brief Copies colour attachment 0 into the window's default framebuffer. */
  void blitToDefault(int width, int height, int toWidth = 0, int toHeight = 0) const;

 private:
  Object<FramebufferTraits> object_;
};

/** @brief Binds the default (window) framebuffer for drawing with a viewport. */
void bindDefaultFramebuffer(int width, int height);
/** @brief Reads the default framebuffer's back buffer into a top-row-first RGBA8 image. */
io::Image readDefaultFramebuffer(int width, int height);

/** @brief A linked program; uniforms are set by name with their locations cached. */
/**
 * @brief A linked program. Uniforms are set by name; a name that none of its stages declares
 * (a typo, or a uniform that moved into a block) is a programmer's mistake: it asserts in debug
 * builds and is recorded for unknownUniforms() in every build. A declared uniform the compiler
 * optimised out is fine (it is simply not set).
 */
class Program {
 public:
  Program() = default;
  /** @brief Takes @p name; @p declared: the uniform names its stages' sources declare. */
  Program(unsigned name, std::unordered_set<std::string> declared)
      : object_(name), declared_(std::move(declared)) {}
  void use() const;
  void set(const std::string& uniform, int value);
  void set(const std::string& uniform, const glm::ivec3& value);
  void set(const std::string& uniform, float value);
  void set(const std::string& uniform, const glm::vec2& value);
  void set(const std::string& uniform, const glm::vec3& value);
  void set(const std::string& uniform, const glm::vec4& value);
  void set(const std::string& uniform, const glm::mat3& value);
  void set(const std::string& uniform, const glm::mat4& value);
  explicit operator bool() const { return bool(object_); }
  unsigned name() const { return object_.name(); }

 private:
  int location(const std::string& uniform);
  Object<ProgramTraits> object_;
  std::unordered_set<std::string> declared_;
  std::unordered_map<std::string, int> locations_;
};

/** @brief Every uniform name set on a program that does not declare it, since the start. */
std::vector<std::string> unknownUniforms();
/**
 * @brief Whether setting an undeclared uniform asserts (the default in debug builds; release
 * builds only record it). Tests of the check itself turn it off.
 */
bool setUnknownUniformsFatal(bool fatal);  ///< returns the previous setting

}  // namespace atmo::gl
