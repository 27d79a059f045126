#include "atmoglobe/globe/label_pass.hpp"

#include "atmoglobe/core/shader_interface.hpp"

#include <stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <fstream>
#include <iterator>
#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/labels.hpp"

namespace atmo::globe {

namespace {

// Latin-1: ASCII plus the degree sign and accented names.
constexpr int kFirstChar = 32, kCharCount = 224;

// The Latin-1 code points of UTF-8 text; anything beyond U+00FF becomes '?'.
std::vector<int> latin1(const std::string& text) {
  std::vector<int> out;
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    if (b < 0x80) {
      out.push_back(b);
      i += 1;
    } else if ((b & 0xE0) == 0xC0 && i + 1 < text.size()) {
      const int cp = ((b & 0x1F) << 6) | (static_cast<unsigned char>(text[i + 1]) & 0x3F);
      out.push_back(cp < 256 ? cp : '?');
      i += 2;
    } else {
      out.push_back('?');
      i += 1;
      while (i < text.size() && (static_cast<unsigned char>(text[i]) & 0xC0) == 0x80) ++i;
    }
  }
  return out;
}

}  // namespace

struct LabelVertex {
  glm::vec2 pixel;
  glm::vec2 uv;
  glm::vec4 color;
  glm::vec3 anchor;
  glm::vec2 anchorPixel;
  float kind;
};

Result<LabelPass> LabelPass::create(const gl::ShaderLibrary& shaders, const std::string& fontPath,
                                    float pixelHeight) {
  auto program = shaders.graphics("overlay_labels.vert", "overlay_labels.frag");
  if (!program) return program.error();
  LabelPass pass;
  pass.program_ = std::move(program.value());
  pass.pixelHeight_ = pixelHeight;
  std::ifstream in(fontPath, std::ios::binary);
  std::vector<unsigned char> ttf((std::istreambuf_iterator<char>(in)), {});
  std::vector<unsigned char> bitmap(std::size_t(pass.atlasSize_ * pass.atlasSize_));
  std::vector<stbtt_bakedchar> baked(kCharCount);
  stbtt_fontinfo info;
  if (!ttf.empty() && stbtt_InitFont(&info, ttf.data(), 0) != 0 &&
      stbtt_BakeFontBitmap(ttf.data(), 0, pixelHeight, bitmap.data(), pass.atlasSize_,
                           pass.atlasSize_, kFirstChar, kCharCount, baked.data()) > 0) {
    int ascent = 0, descent = 0, gap = 0;
    stbtt_GetFontVMetrics(&info, &ascent, &descent, &gap);
    pass.ascent_ = float(ascent) * stbtt_ScaleForPixelHeight(&info, pixelHeight);
    for (const auto& b : baked)
      pass.glyphs_.push_back({float(b.x0), float(b.y0), float(b.x1), float(b.y1), b.xoff, b.yoff,
                              b.xadvance});
    std::vector<float> texels(bitmap.size());
    for (std::size_t i = 0; i < bitmap.size(); ++i) texels[i] = float(bitmap[i]) / 255.0f;
    pass.atlas_ = gl::Texture::create2D(gl::Format::R8, pass.atlasSize_, pass.atlasSize_);
    pass.atlas_.uploadFloat(texels, 1);
    pass.hasFont_ = true;
  } else {
    pass.atlas_ = gl::Texture::create2D(gl::Format::R8, 1, 1);
    pass.atlas_.uploadFloat(std::vector<float>{0.0f}, 1);
  }
  return pass;
}

double LabelPass::measure(const std::string& text) const {
  double w = 0.0;
  if (!hasFont_) return w;
  for (int cp : latin1(text)) {
    const int c = cp - kFirstChar;
    if (c >= 0 && c < kCharCount) w += double(glyphs_[std::size_t(c)].advance);
  }
  return w;
}

namespace {

// Six vertices (two triangles) of a screen-space quad for mark @p m at pixel @p px.
void addQuad(std::vector<LabelVertex>& v, glm::vec2 lo, glm::vec2 hi, glm::vec2 uvLo,
             glm::vec2 uvHi, const Mark& m, const glm::dvec3& px, float kind,
             const glm::dvec3& eye, int height) {
  const glm::vec3 anchor(m.positionMeters - eye);
  // Window pixels have y up; the placement worked with y down.
  const glm::vec2 anchorPx(float(px.x), float(double(height) - px.y));
  const glm::vec4 color(m.colorLinear, 1.0f);
  const LabelVertex c[4] = {{{lo.x, lo.y}, {uvLo.x, uvLo.y}, color, anchor, anchorPx, kind},
                            {{hi.x, lo.y}, {uvHi.x, uvLo.y}, color, anchor, anchorPx, kind},
                            {{hi.x, hi.y}, {uvHi.x, uvHi.y}, color, anchor, anchorPx, kind},
                            {{lo.x, hi.y}, {uvLo.x, uvHi.y}, color, anchor, anchorPx, kind}};
  v.insert(v.end(), {c[0], c[1], c[2], c[0], c[2], c[3]});
}

// A mark is drawn when it projects into the image, in front of the horizon, where the surface
// faces the camera.
bool markVisible(const geo::Camera& camera, const Mark& m, const glm::dvec3& p) {
  if (p.z <= 0.0 || p.x < 0.0 || p.y < 0.0 || p.x >= camera.widthPx() || p.y >= camera.heightPx())
    return false;
  // Beyond the horizon: the sphere is hit before the mark (a little below the surface, so
  // marks on the ground stay).
  const glm::dvec3 eye = camera.positionMeters();
  const glm::dvec3 to = m.positionMeters - eye;
  const double dist = glm::length(to);
  const double hit = geo::intersectSphere(eye, to / dist, geo::kEarthRadiusMeters - 100.0);
  if (hit > 0.0 && hit < dist * 0.999) return false;
  // Near the limb labels crowd and read sideways: only where the surface faces the camera.
  return glm::dot(glm::normalize(m.positionMeters), -to / dist) >= 0.2;
}

}  // namespace

std::vector<LabelVertex> LabelPass::vertices(const geo::Camera& camera,
                                             const std::vector<Mark>& marks,
                                             std::size_t& placedCount) const {
  const int width = camera.widthPx(), height = camera.heightPx();
  const glm::dvec3 eye = camera.positionMeters();
  std::vector<LabelCandidate> candidates;
  std::vector<glm::dvec3> pixels(marks.size());
  std::vector<bool> visible(marks.size(), false);
  for (std::size_t i = 0; i < marks.size(); ++i) {
    const Mark& m = marks[i];
    const glm::dvec3 p = camera.projectToPixel(m.positionMeters);
    if (!markVisible(camera, m, p)) continue;
    visible[i] = true;
    pixels[i] = p;
    if (!m.text.empty() && hasFont_)
      candidates.push_back({glm::dvec2(p.x, p.y),
                            glm::dvec2(measure(m.text), double(pixelHeight_)), m.priority, i,
                            m.sparse});
  }
  const std::vector<PlacedLabel> placed = placeLabels(candidates, 3.0, width, height);
  placedCount = placed.size();
  std::vector<LabelVertex> v;
  // Dots closer than 7 px to one already drawn would merge into a smear: thinned in order.
  std::vector<glm::vec2> dots;
  for (std::size_t i = 0; i < marks.size(); ++i) {
    if (!visible[i] || !marks[i].dot) continue;
    const glm::vec2 c(float(pixels[i].x), float(double(height) - pixels[i].y));
    const bool crowded = std::any_of(dots.begin(), dots.end(),
                                     [&](const glm::vec2& d) { return glm::length(d - c) < 7.0f; });
    if (crowded) continue;
    dots.push_back(c);
    addQuad(v, c - glm::vec2(5.0f), c + glm::vec2(5.0f), glm::vec2(-1.0f), glm::vec2(1.0f),
            marks[i], pixels[i], 1.0f, eye, height);
  }
  for (const PlacedLabel& p : placed) {
    const Mark& m = marks[p.id];
    float x = float(p.cornerPx.x);
    const float baseline = float(p.cornerPx.y) + ascent_;  // y down
    for (int cp : latin1(m.text)) {
      const int c = cp - kFirstChar;
      if (c < 0 || c >= kCharCount) continue;
      const Glyph& g = glyphs_[std::size_t(c)];
      const float x0 = x + g.xoff, y0 = baseline + g.yoff;  // y down
      const float x1 = x0 + (g.x1 - g.x0), y1 = y0 + (g.y1 - g.y0);
      // Flip to window y; the atlas's rows run top to bottom as uploaded.
      addQuad(v, {x0, float(height) - y1}, {x1, float(height) - y0}, {g.x0, g.y1}, {g.x1, g.y0},
              m, pixels[p.id], 0.0f, eye, height);
      x += g.advance;
    }
  }
  return v;
}

std::size_t LabelPass::draw(gl::Device& device, const geo::Camera& camera,
                            const frame::CameraBlock& cameraBlock,
                            const gl::Texture& surfacePosition, const std::vector<Mark>& marks,
                            const gl::Texture* volume) {
  std::size_t placedCount = 0;
  const std::vector<LabelVertex> v = vertices(camera, marks, placedCount);
  if (v.empty()) return placedCount;
  gl::Buffer buffer = gl::Buffer::create(v.size() * sizeof(LabelVertex), v.data());
  gl::VertexArray vao = gl::VertexArray::create();
  vao.setVertexBuffer(0, buffer, sizeof(LabelVertex));
  vao.setFloatAttribute(0, 0, 2, offsetof(LabelVertex, pixel));
  vao.setFloatAttribute(1, 0, 2, offsetof(LabelVertex, uv));
  vao.setFloatAttribute(2, 0, 4, offsetof(LabelVertex, color));
  vao.setFloatAttribute(3, 0, 3, offsetof(LabelVertex, anchor));
  vao.setFloatAttribute(4, 0, 2, offsetof(LabelVertex, anchorPixel));
  vao.setFloatAttribute(5, 0, 1, offsetof(LabelVertex, kind));
  device.state().apply({gl::DepthTest::Off, false, gl::Blend::PremultipliedOver, gl::Cull::Off});
  program_.use();
  cameraBlock.bind();
  atlas_.bind(ATMO_LABELS_ATLAS);
  surfacePosition.bind(ATMO_LABELS_SURFACE);
  if (!clearVolume_.name()) {
    clearVolume_ = gl::Texture::create2D(gl::Format::RGBA16F, 1, 1);
    clearVolume_.uploadFloat(std::vector<float>{0.0f, 0.0f, 0.0f, 0.0f}, 4);
  }
  (volume != nullptr ? *volume : clearVolume_).bind(ATMO_LABELS_VOLUME);
  program_.set("uHasVolume", volume != nullptr ? 1 : 0);
  vao.draw(gl::Primitive::Triangles, 0, int(v.size()));
  return placedCount;
}

}  // namespace atmo::globe
