#pragma once
/** @file
 * A small 2D canvas over an io::Image for plots the CPU draws (the section export's axes and
 * colour bar): filled rectangles and anti-aliased TrueType text (stb_truetype, the labels'
 * font). Colours are sRGB bytes.
 */
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/io/image.hpp"

namespace atmo::io {

using Rgb = std::array<std::uint8_t, 3>;

class Canvas {
 public:
  /** @brief A @p width × @p height canvas filled with @p background, text in @p fontPath. The
   * error names the font file when it cannot be read. */
  static Result<Canvas> create(int width, int height, const std::string& fontPath, Rgb background);
  /** @brief A canvas over @p image (moved in; image() gives it back), text in @p fontPath. */
  static Result<Canvas> over(Image image, const std::string& fontPath);
  Canvas(Canvas&&) noexcept;
  Canvas& operator=(Canvas&&) noexcept;
  ~Canvas();

  Image& image() { return image_; }
  /** @brief Pixels [x0, x1) × [y0, y1), clipped to the canvas. */
  void fill(int x0, int y0, int x1, int y1, Rgb colour);
  /** @brief Pixels [x0, x1) × [y0, y1) blended toward @p colour by @p alpha (0…1, on the sRGB
   * bytes, as text is), clipped to the canvas. */
  void blend(int x0, int y0, int x1, int y1, Rgb colour, double alpha);
  /** @brief Width of @p text (UTF-8) at @p pixelHeight, pixels. */
  double textWidth(const std::string& text, double pixelHeight) const;
  /**
   * @brief Draws @p text (UTF-8) at @p pixelHeight so that the point (@p x, @p y) lies at
   * fraction (@p ax, @p ay) of its box (0, 0: top left; 0.5, 0.5: centre); @p upright draws it
   * turned a quarter anticlockwise (reading bottom to top), the box turned with it.
   */
  void text(double x, double y, const std::string& text, double pixelHeight, Rgb colour,
            double ax = 0.0, double ay = 0.0, bool upright = false);

 private:
  Canvas() = default;
  struct Font;
  std::unique_ptr<Font> font_;
  Image image_;
};

}  // namespace atmo::io
