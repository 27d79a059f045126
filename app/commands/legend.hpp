#pragma once
// The legend `render` and `record` draw on their pictures (docs/RECORDING.md, "The legend"):
// the colour bar of the volume's transfer function with the variable's name, units and ticks
// (bottom right, where the viewer draws its own), the data's date and time (bottom left) and
// an optional title (top left), each on a translucent dark box, sized to the picture. The
// corners only: the camera frames the data in the middle. Also the ticks and labels the section
// plot shares.
#include <optional>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/io/canvas.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/volume/transfer_function.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"

namespace atmo::app {

/** Round steps (1, 2 or 5 × 10^n) between @p lo and @p hi, about @p count of them. */
std::vector<double> niceTicks(double lo, double hi, int count);
/** A tick's value as text: the shortest form that keeps its digits (%g). */
std::string tickLabel(double value);
/** A linear colour (0…1 a channel, clamped) as sRGB bytes. */
io::Rgb srgbOf(const glm::dvec4& linear);

/** One colour bar: a transfer function with the variable's name and units. */
struct LegendBar {
  volume::TransferFunction tf;
  std::string variable, units;
  /** Its colours drawn opaque (a 2D field's: its opacity is the layer's, not the function's);
   * otherwise each by its opacity, as the volume shows it. */
  bool opaque = false;
};

/** What the legend says. Empty parts are left out. */
struct LegendText {
  /** Bottom right, the first lowest: the volume's, then the 2D field's. */
  std::vector<LegendBar> bars;
  std::string time;   // the data's date and time (legendTime)
  std::string title;  // --title
  double metersPerPixel = 0.0;  // --scale-bar: the ground's scale at the bottom centre; 0: none
};

/**
 * The ground's metres per pixel across the bottom centre of @p camera's picture (along the row
 * at 85 % of its height, over 100 px about the middle, great-circle distance at sea level); 0
 * where that row is not on the globe (sky, or a view too oblique to measure).
 */
double groundMetersPerPixel(const geo::Camera& camera);
/** groundMetersPerPixel, saying in the log (information) when there is no scale to draw. */
double scaleFor(const geo::Camera& camera);

/**
 * The data's time at @p time (a 0-based step; a fraction lies between two steps) as the legend
 * writes it: ISO labels as "YYYY-MM-DD HH:MM UTC" (interpolated between two steps), other
 * labels (the synthetic storm's "hour 01") as they are, the nearer step's between two.
 */
std::string legendTime(const data::Dataset& dataset, double time);

/** The text height the legend uses on a @p width × @p height picture, pixels (at least 9). */
double legendTextPixels(int width, int height);

/** What draws legends: the font read once (a recording draws one a frame). */
class LegendPainter {
 public:
  /** The font (globe::kDefaultFontPath); the error names it where it cannot be read. */
  static Result<LegendPainter> create();
  /** Draws the legend @p text says over @p image. */
  void draw(io::Image& image, const LegendText& text);

 private:
  explicit LegendPainter(io::Canvas canvas) : canvas_(std::move(canvas)) {}
  io::Canvas canvas_;  // the font, over each picture in turn
};

/** The legend as asked for on the command line: --no-legend, --title, --scale-bar. */
struct LegendOptions {
  bool off = false;
  std::string title;
  bool scaleBar = false;
};
void addLegendOptions(CLI::App& command, LegendOptions& options);

/** The smallest picture a legend is drawn on (9 px text; on a smaller one it covers the data). */
inline constexpr int kLegendMinWidth = 240, kLegendMinHeight = 135;

/**
 * What the legend of a picture of @p o at data time @p time says; none where no legend is
 * drawn: --no-legend, neither a volume nor a 2D field drawn, a picture under kLegendMinWidth ×
 * kLegendMinHeight, or the comparison scene (--layers volume alone: a measurement, compared
 * pixel for pixel with the CPU reference's).
 */
std::optional<LegendText> legendFor(const ViewOptions& o, const LegendOptions& options, double time);
/** The dataset whose time axis the legend's date is read from: the volume's, else the 2D
 * field's (null with neither). */
const data::Dataset* legendDataset(const ViewOptions& o);

}  // namespace atmo::app
