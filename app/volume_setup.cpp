#include "volume_setup.hpp"

#include <fmt/format.h>
#include <cmath>
#include <sstream>

namespace atmo::app {

namespace {

Result<std::vector<double>> numbers(const std::string& option, const std::string& text,
                                    std::size_t count, const std::string& expected) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string part;
  while (std::getline(in, part, ',')) {
    try {
      std::size_t used = 0;
      const double x = std::stod(part, &used);
      if (used != part.size() || !std::isfinite(x)) throw std::invalid_argument(part);
      v.push_back(x);
    } catch (const std::exception&) {
      return makeError(fmt::format("{} '{}': expected {}", option, text, expected));
    }
  }
  if (v.size() != count)
    return makeError(fmt::format("{} '{}': expected {}", option, text, expected));
  return v;
}

}  // namespace

std::string defaultTransfer(const std::string& variable) {
  if (variable == "QCLOUD" || variable == "QICE" || variable == "QSNOW" || variable == "CLOUD")
    return "cloud";
  if (variable == "P" || variable == "W" || variable == "U" || variable == "V") return "diverging";
  if (variable == "TC") return "thermal";
  return "viridis";
}

void addVolumeOptions(CLI::App& c, VolumeOptionsText& t) {
  c.add_option("--var", t.variable, "Variable to draw")->capture_default_str();
  c.add_option("--time", t.time, "Time step, 0-based (fractions blend two steps)")
      ->capture_default_str();
  c.add_option("--tf", t.transfer,
               "Transfer function: cloud, diverging, viridis or FILE.json "
               "(default by variable)");
  c.add_option("--range", t.range,
               "MIN,MAX value range of the transfer function (default: the "
               "step's valid range, symmetric for diverging)");
  c.add_option("--method", t.method, "adaptive or paper")->capture_default_str();
  c.add_option("--samples", t.samples, "Samples per ray for --method paper (1..4096)")
      ->capture_default_str();
  c.add_option("--step", t.step, "Step in voxels for --method adaptive (0.01..8)")
      ->capture_default_str();
  c.add_option("--format", t.format, "Texture format: r32f, r16f or r8")->capture_default_str();
  c.add_option("--extent", t.extent,
               "W,S,E,N degrees: place the data on another extent (west > "
               "east crosses the antimeridian)");
  c.add_option("--grid", t.grid, "Grid of synthetic:isabel, NXxNYxNZ (default 500x500x100)");
  c.add_flag("--no-skipping", t.noSkipping, "Adaptive method without empty-space skipping");
  c.add_flag("--no-preintegration", t.noPreintegration,
             "Adaptive method without pre-integrated segments (the transfer function at each "
             "segment's mean value)");
  c.add_flag("--no-early-stop", t.noEarlyStop, "Adaptive method without early ray termination");
}

Status validateVolumeOptions(const VolumeOptionsText& t) {
  if (auto m = volume::parseMethod(t.method); !m) return m.error();
  if (auto f = volume::parseTextureFormat(t.format); !f) return f.error();
  if (t.samples < 1 || t.samples > 4096)
    return makeError(fmt::format("--samples {}: expected 1..4096", t.samples));
  if (!(t.step >= 0.01 && t.step <= 8.0))
    return makeError(fmt::format("--step {}: expected 0.01..8 voxels", t.step));
  if (!(t.time >= 0.0) || !std::isfinite(t.time))
    return makeError(fmt::format("--time {}: expected a step index >= 0", t.time));
  if (!t.range.empty()) {
    auto r = numbers("--range", t.range, 2, "MIN,MAX with MIN < MAX");
    if (!r) return r.error();
    if (!((*r)[0] < (*r)[1]))
      return makeError(fmt::format("--range '{}': expected MIN < MAX", t.range));
  }
  if (!t.extent.empty()) {
    auto e = numbers("--extent", t.extent, 4, "W,S,E,N in degrees");
    if (!e) return e.error();
    auto g = geo::GeoExtent::fromDegrees((*e)[0], (*e)[1], (*e)[2], (*e)[3]);
    if (!g) return makeError("--extent: " + g.error().message);
  }
  if (!t.grid.empty())
    if (auto g = data::GridSize::parse(t.grid); !g) return g.error();
  return Ok{};
}

Result<data::OpenOptions> dataOpenOptions(const VolumeOptionsText& t) {
  data::OpenOptions o;
  if (!t.grid.empty()) {
    auto g = data::GridSize::parse(t.grid);
    if (!g) return g.error();
    o.syntheticGrid = g.value();
  }
  return o;
}

volume::VolumePlacement placementFor(const data::Dataset& d, const std::string& extentText,
                                     const volume::PreparedVolume& volume) {
  volume::VolumePlacement p;
  p.extent = d.extent();
  if (!extentText.empty()) {
    auto e = numbers("--extent", extentText, 4, "W,S,E,N");
    p.extent = geo::GeoExtent::fromDegrees((*e)[0], (*e)[1], (*e)[2], (*e)[3]).value();
  }
  p.bottomMeters = d.vertical().values.front();
  p.topMeters = d.vertical().values.back();
  // Non-uniform axes are sampled through lookup maps of normalised positions.
  const auto& e = d.extent();
  if (!d.longitude().uniform || (e.isGlobal() && !d.longitude().values.empty())) {
    std::vector<double> pos;
    for (double lon : d.longitude().values)
      pos.push_back(e.longitudeOffsetRadians(lon) / e.widthRadians());
    if (!d.longitude().uniform) p.axes[0] = volume::AxisMap(pos, e.isGlobal());
  }
  if (!d.latitude().uniform) {
    std::vector<double> pos;
    for (double lat : d.latitude().values)
      pos.push_back((lat - e.southRadians()) / e.heightRadians());
    p.axes[1] = volume::AxisMap(pos, false);
  }
  if (!d.vertical().uniform) {
    std::vector<double> pos;
    const double bottom = d.vertical().values.front(), top = d.vertical().values.back();
    for (double z : d.vertical().values) pos.push_back((z - bottom) / (top - bottom));
    p.axes[2] = volume::AxisMap(pos, false);
  }
  p.nx = volume.nx();
  p.ny = volume.ny();
  p.nz = volume.nz();
  return p;
}

Result<LoadedVolume> loadVolume(const data::Dataset& d, const VolumeOptionsText& t) {
  LoadedVolume out;
  auto variable = d.variable(t.variable);
  if (!variable) return variable.error();
  const std::size_t steps = d.time().size();
  if (t.time > double(steps - 1))
    return makeError(fmt::format("--time {}: {} has steps 0..{}", t.time, d.source(), steps - 1));
  const auto step = std::size_t(std::floor(t.time));
  const double fraction = t.time - double(step);
  auto prepare = [&](std::size_t s) -> Result<std::shared_ptr<const volume::PreparedVolume>> {
    auto field = d.readStep(t.variable, s);
    if (!field) return field.error();
    auto prepared = volume::PreparedVolume::prepare(
        field.value(), fmt::format("{} {} step {}", d.source(), t.variable, s));
    if (!prepared) return prepared.error();
    return std::make_shared<const volume::PreparedVolume>(std::move(prepared.value()));
  };
  auto current = prepare(step);
  if (!current) return current.error();
  out.steps.current = current.value();
  if (fraction > 0.0) {
    auto next = prepare(step + 1);
    if (!next) return next.error();
    out.steps.next = next.value();
    out.steps.fraction = fraction;
  }
  out.variable = t.variable;
  out.units = variable.value()->units;
  out.timeLabel = step < d.timeLabels().size() ? d.timeLabels()[step] : std::to_string(step);
  if (out.steps.next)
    out.timeLabel += fmt::format(" + {:.2f} of {}", fraction, d.timeLabels()[step + 1]);
  out.format = volume::parseTextureFormat(t.format).value();
  out.quantizationError =
      out.steps.current->quantizationError(out.format, out.steps.normalization());

  const std::string tfName = t.transfer.empty() ? defaultTransfer(t.variable) : t.transfer;
  const volume::ValueRange valid = out.steps.normalization();
  double lo = valid.min, hi = valid.max;
  if (tfName == "diverging") {
    const double m = std::max(std::abs(lo), std::abs(hi));
    lo = -m;
    hi = m;
  }
  if (!(lo < hi)) hi = lo + 1.0;  // a constant field: any non-empty range shows it
  if (!t.range.empty()) {
    auto r = numbers("--range", t.range, 2, "MIN,MAX");
    lo = (*r)[0];
    hi = (*r)[1];
  }
  const bool file = tfName.size() > 5 && tfName.substr(tfName.size() - 5) == ".json";
  auto tf = !t.transferJson.empty()
                ? volume::TransferFunction::parse(t.transferJson, lo, hi, "state transfer_function")
            : file ? volume::TransferFunction::load(tfName, lo, hi)
                   : volume::TransferFunction::preset(tfName, lo, hi);
  if (!tf) return tf.error();
  out.transfer = tf.value();
  if (!t.range.empty()) out.transfer.setRange(lo, hi);

  out.placement = placementFor(d, t.extent, *out.steps.current);
  out.rayCast.method = volume::parseMethod(t.method).value();
  out.rayCast.samples = t.samples;
  out.rayCast.stepVoxels = t.step;
  out.rayCast.emptySpaceSkipping = !t.noSkipping;
  out.rayCast.preintegrated = !t.noPreintegration;
  out.rayCast.earlyTermination = !t.noEarlyStop;
  return out;
}

}  // namespace atmo::app
