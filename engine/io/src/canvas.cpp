#include "atmoglobe/io/canvas.hpp"

#include <fmt/format.h>
#include <stb_truetype.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iterator>
#include <vector>

namespace atmo::io {

namespace {

// The code points of UTF-8 text; a malformed byte becomes '?'.
std::vector<int> codePoints(const std::string& text) {
  std::vector<int> out;
  for (std::size_t i = 0; i < text.size();) {
    const auto b = static_cast<unsigned char>(text[i]);
    const int extra = b < 0x80 ? 0 : (b >> 5) == 6 ? 1 : (b >> 4) == 14 ? 2 : (b >> 3) == 30 ? 3 : -1;
    if (extra < 0 || i + std::size_t(extra) >= text.size() + (extra == 0 ? 1 : 0)) {
      out.push_back('?');
      ++i;
      continue;
    }
    int c = extra == 0 ? b : b & (0x3f >> extra);
    for (int k = 1; k <= extra; ++k) c = (c << 6) | (static_cast<unsigned char>(text[i + k]) & 0x3f);
    out.push_back(c);
    i += std::size_t(extra) + 1;
  }
  return out;
}

}  // namespace

struct Canvas::Font {
  std::vector<unsigned char> ttf;
  stbtt_fontinfo info{};
};

Canvas::Canvas(Canvas&&) noexcept = default;
Canvas& Canvas::operator=(Canvas&&) noexcept = default;
Canvas::~Canvas() = default;

Result<Canvas> Canvas::over(Image image, const std::string& fontPath) {
  if (image.width <= 0 || image.height <= 0)
    return makeError(fmt::format("canvas {}x{}: expected a positive size", image.width, image.height));
  Canvas c;
  c.font_ = std::make_unique<Font>();
  std::ifstream in(fontPath, std::ios::binary);
  c.font_->ttf = std::vector<unsigned char>((std::istreambuf_iterator<char>(in)), {});
  if (c.font_->ttf.empty() || stbtt_InitFont(&c.font_->info, c.font_->ttf.data(), 0) == 0)
    return makeError(fmt::format("{}: cannot read this TrueType font (Debian: fonts-dejavu-core)",
                                 fontPath));
  c.image_ = std::move(image);
  return c;
}

Result<Canvas> Canvas::create(int width, int height, const std::string& fontPath, Rgb background) {
  if (width <= 0 || height <= 0)
    return makeError(fmt::format("canvas {}x{}: expected a positive size", width, height));
  auto c = over(Image(width, height), fontPath);
  if (c) c->fill(0, 0, width, height, background);
  return c;
}

void Canvas::fill(int x0, int y0, int x1, int y1, Rgb colour) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, image_.width), y1 = std::min(y1, image_.height);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = image_.at(x, y);
      p[0] = colour[0], p[1] = colour[1], p[2] = colour[2], p[3] = 255;
    }
}

void Canvas::blend(int x0, int y0, int x1, int y1, Rgb colour, double alpha) {
  x0 = std::max(x0, 0), y0 = std::max(y0, 0);
  x1 = std::min(x1, image_.width), y1 = std::min(y1, image_.height);
  const double a = std::clamp(alpha, 0.0, 1.0);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      std::uint8_t* p = image_.at(x, y);
      for (int k = 0; k < 3; ++k)
        p[k] = std::uint8_t(std::lround(double(p[k]) + a * double(int(colour[std::size_t(k)]) - int(p[k]))));
      p[3] = 255;
    }
}

double Canvas::textWidth(const std::string& text, double pixelHeight) const {
  const double scale = double(stbtt_ScaleForPixelHeight(&font_->info, float(pixelHeight)));
  const std::vector<int> cps = codePoints(text);
  double w = 0.0;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&font_->info, cps[i], &advance, &bearing);
    w += double(advance) * scale;
    if (i + 1 < cps.size()) w += double(stbtt_GetCodepointKernAdvance(&font_->info, cps[i], cps[i + 1])) * scale;
  }
  return w;
}

void Canvas::text(double x, double y, const std::string& text, double pixelHeight, Rgb colour,
                  double ax, double ay, bool upright) {
  const stbtt_fontinfo& f = font_->info;
  const double scale = double(stbtt_ScaleForPixelHeight(&f, float(pixelHeight)));
  const float fs = float(scale);
  int ascent = 0, descent = 0, gap = 0;
  stbtt_GetFontVMetrics(&f, &ascent, &descent, &gap);
  // The text laid out in its own box (w × h, baseline at the ascent), then placed.
  const int w = int(std::ceil(textWidth(text, pixelHeight))) + 2;
  const int h = int(std::ceil(double(ascent - descent) * scale)) + 2;
  std::vector<float> cover(std::size_t(w) * std::size_t(h), 0.0f);
  const std::vector<int> cps = codePoints(text);
  double pen = 1.0;
  const int baseline = int(std::round(double(ascent) * scale)) + 1;
  for (std::size_t i = 0; i < cps.size(); ++i) {
    int x0, y0, x1, y1;
    stbtt_GetCodepointBitmapBox(&f, cps[i], fs, fs, &x0, &y0, &x1, &y1);
    const int gw = x1 - x0, gh = y1 - y0;
    if (gw > 0 && gh > 0) {
      std::vector<unsigned char> glyph(std::size_t(gw) * std::size_t(gh));
      stbtt_MakeCodepointBitmap(&f, glyph.data(), gw, gh, gw, fs, fs, cps[i]);
      const int ox = int(std::round(pen)) + x0, oy = baseline + y0;
      for (int gy = 0; gy < gh; ++gy)
        for (int gx = 0; gx < gw; ++gx) {
          const int cx = ox + gx, cy = oy + gy;
          if (cx < 0 || cy < 0 || cx >= w || cy >= h) continue;
          float& c = cover[std::size_t(cy) * std::size_t(w) + std::size_t(cx)];
          c = std::max(c, float(glyph[std::size_t(gy) * std::size_t(gw) + std::size_t(gx)]) / 255.0f);
        }
    }
    int advance = 0, bearing = 0;
    stbtt_GetCodepointHMetrics(&f, cps[i], &advance, &bearing);
    pen += double(advance) * scale;
    if (i + 1 < cps.size()) pen += double(stbtt_GetCodepointKernAdvance(&f, cps[i], cps[i + 1])) * scale;
  }
  // Placed: upright turns the box a quarter anticlockwise (its width runs up the canvas).
  const int bw = upright ? h : w, bh = upright ? w : h;
  const int left = int(std::round(x - ax * bw)), top = int(std::round(y - ay * bh));
  for (int by = 0; by < bh; ++by)
    for (int bx = 0; bx < bw; ++bx) {
      const int tx = upright ? w - 1 - by : bx, ty = upright ? bx : by;
      const float a = cover[std::size_t(ty) * std::size_t(w) + std::size_t(tx)];
      const int cx = left + bx, cy = top + by;
      if (a <= 0.0f || cx < 0 || cy < 0 || cx >= image_.width || cy >= image_.height) continue;
      std::uint8_t* p = image_.at(cx, cy);
      for (int k = 0; k < 3; ++k)
        p[k] = std::uint8_t(std::lround(float(p[k]) + a * float(int(colour[std::size_t(k)]) - int(p[k]))));
    }
}

}  // namespace atmo::io
