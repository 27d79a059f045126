#include "commands/legend.hpp"

#include <fmt/format.h>
#include <glm/geometric.hpp>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <optional>

#include "atmoglobe/data/time_axis.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/label_pass.hpp"
#include "atmoglobe/io/srgb.hpp"

namespace atmo::app {

std::vector<double> niceTicks(double lo, double hi, int count) {
  const double raw = (hi - lo) / std::max(count, 1);
  if (!(raw > 0.0)) return {lo};
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  double step = p;
  for (double m : {1.0, 2.0, 5.0, 10.0})
    if (m * p >= raw) {
      step = m * p;
      break;
    }
  std::vector<double> out;
  for (double v = std::ceil(lo / step - 1e-9) * step; v <= hi + 1e-9 * step; v += step)
    out.push_back(std::abs(v) < 1e-12 * step ? 0.0 : v);
  return out;
}

std::string tickLabel(double v) { return fmt::format("{:g}", v); }

io::Rgb srgbOf(const glm::dvec4& linear) {
  return {io::srgbByte(std::clamp(linear.x, 0.0, 1.0)), io::srgbByte(std::clamp(linear.y, 0.0, 1.0)),
          io::srgbByte(std::clamp(linear.z, 0.0, 1.0))};
}

namespace {

std::string utcText(std::time_t seconds) {
  std::tm t{};
  gmtime_r(&seconds, &t);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%d %H:%M UTC", &t);
  return text;
}

}  // namespace

std::string legendTime(const data::Dataset& d, double time) {
  const auto& labels = d.timeLabels();
  if (labels.empty() || (labels.size() == 1 && labels.front() == data::kNoTimeAxisLabel)) return {};
  const double t = std::clamp(time, 0.0, double(labels.size() - 1));
  const auto step = std::size_t(std::floor(t));
  const std::size_t next = std::min(step + 1, labels.size() - 1);
  const double f = t - double(step);
  const auto a = data::isoSeconds(labels[step]), b = data::isoSeconds(labels[next]);
  if (a && b) return utcText(std::time_t(std::llround(*a + f * (*b - *a))));
  return labels[f < 0.5 ? step : next];
}

double legendTextPixels(int width, int height) {
  // A 16:9 picture's height, or less for a narrow one; 9 px where that is smaller (the least
  // that DejaVu Sans reads at).
  return std::max(9.0, std::min(double(width) * 9.0 / 16.0, double(height)) / 36.0);
}

namespace {

constexpr io::Rgb kInk{235, 235, 235}, kBox{0, 0, 0}, kFrame{170, 170, 170};
constexpr double kBoxAlpha = 0.55;

// A line of text on its own box, the box's top left corner at (x, y).
void textBox(io::Canvas& c, double x, double y, const std::string& text, double fs) {
  const double pad = 0.45 * fs, w = c.textWidth(text, fs);
  c.blend(int(x), int(y), int(std::ceil(x + w + 2.0 * pad)), int(std::ceil(y + 1.3 * fs + 2.0 * pad)),
          kBox, kBoxAlpha);
  c.text(x + pad, y + pad, text, fs, kInk);
}

// A colour bar, bottom right, its box's bottom at @p bottom: its colours composited over the
// box by their opacity (scaled to the function's most opaque, so where it is transparent reads
// dark) or opaque, the name and units above, the ticks below. Gives the box's top.
double colourBar(io::Canvas& c, const LegendBar& bar, double fs, double bottom) {
  const volume::TransferFunction& tf = bar.tf;
  const int width = c.image().width;
  const double margin = 0.8 * fs, pad = 0.5 * fs;
  const std::string title = bar.units.empty() ? bar.variable
                                              : fmt::format("{} ({})", bar.variable, bar.units);
  const double barW = std::clamp(0.3 * width, 8.0 * fs, std::max(8.0 * fs, 0.45 * width));
  const double boxW = std::max(barW, c.textWidth(title, fs)) + 2.0 * pad;
  const double barH = 0.9 * fs, tickFs = 0.85 * fs;
  const double boxH = pad + 1.25 * fs + barH + 0.3 * fs + 1.2 * tickFs + pad;
  const double x0 = width - margin - boxW, y0 = bottom - boxH;
  c.blend(int(x0), int(y0), int(std::ceil(x0 + boxW)), int(std::ceil(y0 + boxH)), kBox, kBoxAlpha);
  c.text(x0 + pad, y0 + pad, title, fs, kInk);
  const int bx0 = int(std::lround(x0 + pad)), bx1 = int(std::lround(x0 + pad + barW));
  const int by0 = int(std::lround(y0 + pad + 1.25 * fs)), by1 = by0 + int(std::lround(barH));
  double most = 0.0;
  for (const auto& e : tf.table()) most = std::max(most, double(e.w));
  const double lo = tf.minValue(), hi = tf.maxValue();
  for (int x = bx0; x < bx1; ++x) {
    const glm::dvec4 colour = tf.evaluate(lo + (x - bx0 + 0.5) / double(bx1 - bx0) * (hi - lo));
    c.blend(x, by0, x + 1, by1, srgbOf(colour),
            bar.opaque ? 1.0 : most > 0.0 ? colour.w / most : 1.0);
  }
  // Ticks about 3.5 font heights apart; a label that would touch the last one drawn is left out.
  double lastRight = -1e30;
  for (double v : niceTicks(lo, hi, std::max(2, int((bx1 - bx0) / (3.5 * fs))))) {
    const int x = bx0 + int(std::lround((v - lo) / (hi - lo) * (bx1 - bx0 - 1)));
    c.fill(x, by1, x + 1, by1 + int(std::lround(0.3 * fs)), kFrame);
    const std::string label = tickLabel(v);
    const double w = c.textWidth(label, tickFs);
    const double left = std::clamp(x - 0.5 * w, x0 + 0.2 * pad, x0 + boxW - 0.2 * pad - w);
    if (left < lastRight + 0.5 * tickFs) continue;
    c.text(left, by1 + 0.3 * fs, label, tickFs, kInk);
    lastRight = left + w;
  }
  return y0;
}

// The scale bar, bottom centre: a round length (1, 2 or 5 × 10^n m) between 8 and 20 % of the
// picture's width at the measured scale, its ends ticked, the length above it.
void scaleBar(io::Canvas& c, double metersPerPixel, double fs) {
  const int width = c.image().width, height = c.image().height;
  const double lo = 0.08 * width * metersPerPixel, decade = std::pow(10.0, std::ceil(std::log10(lo)));
  double length = decade;  // the first of decade/10, /5, /2 and decade that is lo or more
  for (double m : {0.1, 0.2, 0.5})
    if (m * decade >= lo) {
      length = m * decade;
      break;
    }
  const double px = length / metersPerPixel;
  const std::string label = length >= 1000.0 ? fmt::format("{:g} km", length / 1000.0)
                                             : fmt::format("{:g} m", length);
  const double margin = 0.8 * fs, pad = 0.5 * fs, thick = std::max(2.0, 0.3 * fs);
  const double boxW = std::max(px, c.textWidth(label, 0.85 * fs)) + 2.0 * pad;
  const double boxH = pad + 1.1 * fs + thick + 0.4 * fs + pad;
  const double x0 = 0.5 * (width - boxW), y0 = height - margin - boxH;
  c.blend(int(x0), int(y0), int(std::ceil(x0 + boxW)), int(std::ceil(y0 + boxH)), kBox, kBoxAlpha);
  c.text(0.5 * width, y0 + pad, label, 0.85 * fs, kInk, 0.5, 0.0);
  const int bx0 = int(std::lround(0.5 * (width - px))), bx1 = bx0 + int(std::lround(px));
  const int by0 = int(std::lround(y0 + pad + 1.1 * fs)), by1 = by0 + int(std::lround(thick));
  c.fill(bx0, by0, bx1, by1, kInk);
  const int tick = int(std::lround(0.4 * fs));
  c.fill(bx0, by0 - tick, bx0 + 2, by1, kInk);
  c.fill(bx1 - 2, by0 - tick, bx1, by1, kInk);
}

}  // namespace

double groundMetersPerPixel(const geo::Camera& camera) {
  const double y = 0.85 * camera.heightPx(), x = 0.5 * camera.widthPx();
  glm::dvec3 ground[2];
  for (int i = 0; i < 2; ++i) {
    const auto hit = camera.groundAt(x + (i == 0 ? -50.0 : 50.0), y);
    if (!hit) return 0.0;
    ground[i] = glm::normalize(*hit);
  }
  const double angle = std::atan2(glm::length(glm::cross(ground[0], ground[1])),
                                  glm::dot(ground[0], ground[1]));
  return angle * geo::kEarthRadiusMeters / 100.0;
}

double scaleFor(const geo::Camera& camera) {
  const double scale = groundMetersPerPixel(camera);
  if (scale <= 0.0) spdlog::info("--scale-bar: the bottom of the picture is not on the globe; no scale bar");
  return scale;
}

Result<LegendPainter> LegendPainter::create() {
  auto canvas = io::Canvas::over(io::Image(1, 1), globe::kDefaultFontPath);
  if (!canvas) return canvas.error();
  return LegendPainter(std::move(canvas.value()));
}

void LegendPainter::draw(io::Image& image, const LegendText& text) {
  const double fs = legendTextPixels(image.width, image.height);
  io::Canvas& c = canvas_;
  c.image() = std::move(image);
  const double margin = 0.8 * fs;
  double bottom = c.image().height - margin;
  for (const LegendBar& bar : text.bars) bottom = colourBar(c, bar, fs, bottom) - 0.4 * fs;
  if (!text.time.empty())
    textBox(c, margin, c.image().height - margin - 1.3 * fs - 0.9 * fs, text.time, fs);
  if (!text.title.empty()) textBox(c, margin, margin, text.title, 1.2 * fs);
  if (text.metersPerPixel > 0.0) scaleBar(c, text.metersPerPixel, fs);
  image = std::move(c.image());
}

void addLegendOptions(CLI::App& c, LegendOptions& o) {
  c.add_flag("--no-legend", o.off,
             "Leave the legend out (the colour bar with the variable, units and ticks, and the "
             "data's date; not drawn on the comparison scene, --layers volume)");
  c.add_option("--title", o.title, "A title, top left, with the legend");
  c.add_flag("--scale-bar", o.scaleBar,
             "A scale bar, bottom centre, with the legend: a round length at the ground's scale "
             "across the bottom of the picture");
}

const data::Dataset* legendDataset(const ViewOptions& o) {
  if (o.loaded) return &o.loaded->stream->dataset();
  return o.field ? o.field->dataset.get() : nullptr;
}

std::optional<LegendText> legendFor(const ViewOptions& o, const LegendOptions& options, double time) {
  const bool volume = o.loaded && o.frame.layers.has(scene::Layer::Volume);
  if (options.off || (!volume && !o.field) || o.frame.comparisonScene()) return std::nullopt;
  if (o.widthPx < kLegendMinWidth || o.heightPx < kLegendMinHeight) {
    spdlog::info("no legend on a {}x{} picture: it needs {}x{} or more, or it covers the data",
                 o.widthPx, o.heightPx, kLegendMinWidth, kLegendMinHeight);
    return std::nullopt;
  }
  LegendText text;
  if (volume) text.bars.push_back({o.loaded->transfer, o.loaded->variable, o.loaded->units, false});
  if (o.field) text.bars.push_back({o.field->transfer, o.field->variable, o.field->units, true});
  text.time = legendTime(*legendDataset(o), time);
  text.title = options.title;
  return text;
}

}  // namespace atmo::app
