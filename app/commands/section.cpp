// atmoglobe section: a vertical section of a variable along a path of great-circle segments,
// exported as a picture (distance against height, with axes and a colour bar), a CSV and a
// NetCDF file. Every value is sampled by engine/reference's Probe, the sampler `atmoglobe
// probe` uses, so the files' values are probe's at the same points: along the path no coarser
// than the grid (volume::samplePath), at the grid's own levels.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>

#include "atmoglobe/data/section_file.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/label_pass.hpp"
#include "atmoglobe/io/atomic_file.hpp"
#include "atmoglobe/io/canvas.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/reference/section_samples.hpp"
#include "atmoglobe/volume/section.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/report.hpp"
#include "commands/commands.hpp"
#include "cli/outputs.hpp"
#include "cli/volume_options.hpp"
#include "commands/legend.hpp"

namespace atmo::app {

namespace {

struct SectionCommand {
  DataText source;  // DATA, --var, --time, --grid
  std::string points;            // "LON,LAT;LON,LAT;..."
  std::vector<std::string> out;  // .png, .csv, .nc: one of each at most
  std::string size = "960x480";
  std::string tf;     // the picture's colours (default viridis)
  std::string range;  // MIN,MAX
};

using reference::ProbeValue;

// The smallest picture the plot fits in (axes, labels, colour bar around a useful area).
constexpr int kMinPlotWidth = 320, kMinPlotHeight = 200;

std::string degreesText(const volume::SectionPoint& p) {
  return fmt::format("{:.2f}, {:.2f}", geo::degrees(p.longitudeRadians),
                     geo::degrees(p.latitudeRadians));
}

struct Plot {
  const volume::LoadedVolume& volume;
  const reference::Probe& probe;
  const volume::Section& section;
  std::string title;
};

// The section as a picture: each pixel of the plot area sampled at its distance and height,
// coloured by the section's transfer function; missing data grey, off the data white.
Result<io::Image> drawPlot(const Plot& plot, int width, int height) {
  constexpr io::Rgb kWhite{255, 255, 255}, kInk{30, 30, 30}, kMissing{150, 150, 150},
      kGuide{90, 90, 90};
  auto canvas = io::Canvas::create(width, height, globe::kDefaultFontPath, kWhite);
  if (!canvas) return canvas.error();
  io::Canvas& c = canvas.value();
  const double fs = std::clamp(height / 30.0, 11.0, 28.0);
  const int left = int(4.6 * fs), right = int(7.0 * fs), top = int(2.6 * fs),
            bottom = int(3.4 * fs);
  const int x0 = left, x1 = width - right, y0 = top, y1 = height - bottom;
  const auto& pl = plot.volume.placement;
  const double lengthKm = volume::pathLengthMeters(plot.section.points) / 1000.0;
  const double zLo = pl.bottomMeters / 1000.0, zHi = pl.topMeters / 1000.0;
  const auto& tf = plot.section.transfer;
  // The plot area, one probe per pixel, rows in parallel.
  const int pw = x1 - x0, ph = y1 - y0;
  std::vector<volume::PathSample> columns(static_cast<std::size_t>(pw));
  for (int i = 0; i < pw; ++i)
    columns[std::size_t(i)] =
        volume::pointAlong(plot.section.points, (i + 0.5) / pw * lengthKm * 1000.0);
  io::Image& image = c.image();
  tbb::parallel_for(tbb::blocked_range<int>(0, ph), [&](const tbb::blocked_range<int>& rows) {
    for (int j = rows.begin(); j < rows.end(); ++j) {
      const double z = (zHi - (j + 0.5) / ph * (zHi - zLo)) * 1000.0;
      for (int i = 0; i < pw; ++i) {
        const auto& s = columns[std::size_t(i)];
        const ProbeValue v = plot.probe.at(s.longitudeRadians, s.latitudeRadians, z);
        const io::Rgb rgb =
            v.status == ProbeValue::Status::Value
                ? srgbOf(tf.evaluate(std::clamp(v.value, tf.minValue(), tf.maxValue())))
                : v.status == ProbeValue::Status::Missing ? kMissing : kWhite;
        std::uint8_t* p = image.at(x0 + i, y0 + j);
        p[0] = rgb[0], p[1] = rgb[1], p[2] = rgb[2], p[3] = 255;
      }
    }
  });
  // The path's corners as guides, labelled P1.. above the plot.
  double at = 0.0;
  for (std::size_t k = 0; k < plot.section.points.size(); ++k) {
    if (k > 0) at += volume::centralAngle(plot.section.points[k - 1], plot.section.points[k]) *
                     geo::kEarthRadiusMeters / 1000.0;
    const int x = x0 + int(std::lround(at / lengthKm * pw));
    if (k > 0 && k + 1 < plot.section.points.size())
      for (int y = y0; y < y1; y += 6) c.fill(x, y, x + 1, std::min(y + 3, y1), kGuide);
    c.text(x, y0 - 0.15 * fs, fmt::format("P{}", k + 1), 0.8 * fs, kInk, 0.5, 1.0);
  }
  // Axes, ticks and labels: distance along the path (km) and altitude (km).
  c.fill(x0 - 1, y0, x0, y1 + 1, kInk);
  c.fill(x0 - 1, y1, x1, y1 + 1, kInk);
  for (double v : niceTicks(0.0, lengthKm, std::max(2, pw / int(6 * fs)))) {
    const int x = x0 + int(std::lround(v / lengthKm * pw));
    c.fill(x, y1, x + 1, y1 + int(0.35 * fs), kInk);
    c.text(x, y1 + 0.45 * fs, tickLabel(v), 0.85 * fs, kInk, 0.5, 0.0);
  }
  c.text(0.5 * (x0 + x1), height - 0.3 * fs, "distance along the path (km)", 0.9 * fs, kInk, 0.5, 1.0);
  for (double v : niceTicks(zLo, zHi, std::max(2, ph / int(3 * fs)))) {
    const int y = y1 - int(std::lround((v - zLo) / (zHi - zLo) * ph));
    c.fill(x0 - int(0.35 * fs), y, x0, y + 1, kInk);
    c.text(x0 - 0.5 * fs, y, tickLabel(v), 0.85 * fs, kInk, 1.0, 0.5);
  }
  c.text(0.35 * fs, 0.5 * (y0 + y1), "altitude (km)", 0.9 * fs, kInk, 0.0, 0.5, true);
  // The colour bar: the transfer function's colours over its range, ticks in data units.
  const int bx0 = x1 + int(1.2 * fs), bx1 = bx0 + int(1.1 * fs);
  for (int y = y0; y < y1; ++y) {
    const double v = tf.minValue() + (y1 - 1 - y + 0.5) / ph * (tf.maxValue() - tf.minValue());
    c.fill(bx0, y, bx1, y + 1, srgbOf(tf.evaluate(v)));
  }
  for (double v : niceTicks(tf.minValue(), tf.maxValue(), std::max(2, ph / int(3 * fs)))) {
    const int y = y1 - 1 - int(std::lround((v - tf.minValue()) / (tf.maxValue() - tf.minValue()) * (ph - 1)));
    c.fill(bx1, y, bx1 + int(0.3 * fs), y + 1, kInk);
    c.text(bx1 + 0.45 * fs, y, tickLabel(v), 0.8 * fs, kInk, 0.0, 0.5);
  }
  c.text(bx0, y0 - 0.15 * fs, plot.volume.units, 0.8 * fs, kInk, 0.0, 1.0);
  c.text(x0, 0.25 * fs, plot.title, fs, kInk, 0.0, 0.0);
  return std::move(c.image());
}

// The --out files by kind: at most one each of .png, .csv and .nc.
struct SectionOutputs {
  std::string png, csv, nc;
};

Result<SectionOutputs> sectionOutputs(const std::vector<std::string>& outs) {
  SectionOutputs o;
  for (const std::string& out : outs) {
    const std::string e = extensionOf(out);
    std::string* slot = e == ".png" ? &o.png : e == ".csv" ? &o.csv : e == ".nc" ? &o.nc : nullptr;
    if (slot == nullptr)
      return makeUsageError(fmt::format("--out '{}': expected a file ending in .png, .csv or .nc", out));
    if (!slot->empty())
      return makeUsageError(fmt::format("--out '{}': a {} file is already asked for ('{}'); "
                                        "expected one file of each kind",
                                        out, e, *slot));
    *slot = out;
  }
  return o;
}

// What to load: the variable at the time, with the section's path and colours.
Result<volume::VolumeRequest> sectionRequest(const SectionCommand& cmd) {
  VolumeOptionsText text;
  text.variable = cmd.source.variable;
  text.time = cmd.source.time;
  text.date = cmd.source.date;
  text.grid = cmd.source.grid;
  auto request = parseVolumeOptions(text);
  if (!request) return asUsage(request.error());
  auto section = parseSectionRequest(cmd.points, cmd.tf, cmd.range, {"--points", "--tf", "--range"});
  if (!section) return asUsage(section.error());
  request->section = std::move(section.value());
  return request;
}

Status runSection(const SectionCommand& cmd) {
  if (cmd.points.empty()) {
    return makeUsageError("--points: expected the path, \"LON,LAT;LON,LAT;...\" (degrees)");
  }
  if (cmd.out.empty()) {
    return makeUsageError("--out: expected one or more files ending in .png, .csv or .nc");
  }
  auto outputs = sectionOutputs(cmd.out);
  if (!outputs) return outputs.error();
  const auto& [pngPath, csvPath, ncPath] = outputs.value();
  auto size = parseImageSize(cmd.size);
  if (!size) return asUsage(size.error());
  const auto [width, height] = size.value();
  if (!pngPath.empty() && (width < kMinPlotWidth || height < kMinPlotHeight)) {
    return makeUsageError(fmt::format("--size '{}': expected at least {}x{} for the plot",
                                      cmd.size, kMinPlotWidth, kMinPlotHeight));
  }
  auto request = sectionRequest(cmd);
  if (!request) return request.error();
  auto open = parseOpenOptions(cmd.source.grid, cmd.source.resample);
  if (!open) return asUsage(open.error());
  std::vector<std::string> inputs;
  if (cmd.source.data.rfind("synthetic:", 0) != 0) inputs.push_back(cmd.source.data);
  if (isTransferFile(cmd.tf)) inputs.push_back(cmd.tf);
  if (auto s = checkOutputs({{"--out", pngPath, ".png"}, {"--out", csvPath, ".csv"},
                             {"--out", ncPath, ".nc"}},
                            inputs);
      !s) {
    return asUsage(s.error());
  }
  auto loaded = openAndLoad(cmd.source.data, open.value(), request.value());
  if (!loaded) return loaded.error();
  const volume::LoadedVolume& v = loaded.value();
  const volume::Section& section = *v.section;
  const reference::Probe probe(reference::sceneOf(v));
  auto sampled = reference::sampleSection(probe, v, section, cmd.source.data);
  if (!sampled) return sampled.error();
  const reference::SectionSamples& samples = sampled.value();
  spdlog::info("section: {} samples along {:.1f} km x {} levels", samples.samples(),
               volume::pathLengthMeters(section.points) / 1000.0, v.placement.nz);
  // Everything is computed: now the files, removed again if one of them cannot be written.
  WrittenFiles written;
  auto fail = [&](const Error& e) {
    written.remove();
    return makeError(e.message);
  };
  if (!csvPath.empty()) {
    if (auto st = io::writeFileAtomic(csvPath, reference::sectionCsv(samples)); !st)
      return fail(st.error());
    written.add(csvPath);
  }
  if (!ncPath.empty()) {
    if (auto st = data::writeSectionNetcdf(samples.table, ncPath); !st) return fail(st.error());
    written.add(ncPath);
  }
  if (!pngPath.empty()) {
    const auto& pts = section.points;
    const std::string route =
        pts.size() == 2 ? fmt::format("{} to {}", degreesText(pts.front()), degreesText(pts.back()))
                        : fmt::format("{} to {} ({} points)", degreesText(pts.front()),
                                      degreesText(pts.back()), pts.size());
    const Plot plot{v, probe, section, fmt::format("{}, {}: {}", v.variable, v.timeLabel, route)};
    auto image = drawPlot(plot, width, height);
    if (!image) return fail(image.error());
    if (auto st = io::writePng(pngPath, image.value()); !st) return fail(st.error());
    written.add(pngPath);
  }
  for (const auto& path : {pngPath, csvPath, ncPath})
    if (!path.empty()) std::printf("%s\n", path.c_str());
  return Ok{};
}

CLI::App* addSection(CLI::App& app, SectionCommand& cmd) {
  CLI::App* c = app.add_subcommand(
      "section", "A vertical section along great-circle segments, exported as a picture "
                 "(distance against altitude, axes, colour bar), CSV and NetCDF");
  addDataOptions(*c, cmd.source);
  c->add_option("--points", cmd.points,
                fmt::format("The path: \"LON,LAT;LON,LAT;...\" (2 to {} points, degrees)",
                            atmo::volume::kMaxSectionPoints))
      ->required();
  c->add_option("--out", cmd.out,
                "FILE.png (the picture), FILE.csv (distance_km,lon_deg,lat_deg,alt_m,VALUE per "
                "sample and level) or FILE.nc; repeatable, one of each kind")
      ->required();
  c->add_option("--size", cmd.size, "The picture's WxH in pixels")->capture_default_str();
  c->add_option("--tf", cmd.tf, transferHelp("The picture's colours", "default viridis"));
  c->add_option("--range", cmd.range, "MIN,MAX of the colours (default: the 1st-99th percentile of the values along the path)");
  return c;
}

}  // namespace

std::unique_ptr<Command> makeSectionCommand() { return commandOf<SectionCommand>(addSection, runSection); }

}  // namespace atmo::app
