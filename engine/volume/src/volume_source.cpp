#include "atmoglobe/volume/volume_source.hpp"

#include "atmoglobe/data/time_axis.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <limits>
#include <tuple>

namespace atmo::volume {

namespace {

// The lookup map of a non-uniform axis from each grid point's normalised position.
template <typename Position>
AxisMap axisMap(const data::Axis& axis, bool wrap, Position position) {
  std::vector<double> positions;
  positions.reserve(axis.values.size());
  for (double v : axis.values) positions.push_back(position(v));
  return AxisMap(positions, wrap);
}


}  // namespace

namespace {

// A surface's colours: viridis where none were asked for.
TransferRequest withDefaultPreset(TransferRequest colours) {
  if (colours.preset.empty() && colours.file.empty() && colours.json.empty())
    colours.preset = "viridis";
  return colours;
}

// The grid as the file has it: its extent (or the override), altitudes, size, non-uniform axes.
VolumePlacement gridPlacement(const data::Dataset& d, const std::optional<geo::GeoExtent>& extent) {
  VolumePlacement p;
  const geo::GeoExtent& e = d.extent();
  // A lattice is placed by its projection: an extent override cannot move it.
  p.extent = d.lattice() ? e : extent.value_or(e);
  std::tie(p.bottomMeters, p.topMeters) = d.levelBounds();
  p.columns = d.columnLevels();
  p.nx = d.longitude().size();
  p.ny = d.latitude().size();
  p.nz = d.vertical().size();
  p.rotation = d.gridRotation();
  p.lattice = d.lattice();  // its axes are the lattice's nodes: uniform, no maps
  // Non-uniform axes are sampled through lookup maps of normalised positions, relative to the
  // data's own extent (an extent override moves the grid, not the points within it).
  if (!d.longitude().uniform)
    p.axes[0] = axisMap(d.longitude(), !d.lattice() && e.isGlobal(), [&](double lon) {
      return e.longitudeOffsetRadians(lon) / e.widthRadians();
    });
  if (!d.latitude().uniform)
    p.axes[1] = axisMap(d.latitude(), false, [&](double lat) {
      return (lat - e.southRadians()) / e.heightRadians();
    });
  const double bottom = p.bottomMeters, span = p.topMeters - p.bottomMeters;
  if (!d.vertical().uniform && !p.columns)
    p.axes[2] = axisMap(d.vertical(), false, [&](double z) { return (z - bottom) / span; });
  return p;
}

// The normalised latitude position of each row on the placed extent.
std::vector<double> rowPositions(const VolumePlacement& p) {
  if (!p.axes[1].empty()) return p.axes[1].positions();
  std::vector<double> t(p.ny);
  for (std::size_t j = 0; j < p.ny; ++j) t[j] = double(j) / double(std::max<std::size_t>(p.ny - 1, 1));
  return t;
}

}  // namespace

PolarCaps polarCapsFor(const data::Dataset& d, const std::optional<geo::GeoExtent>& extent) {
  PolarCaps caps;
  const geo::GeoExtent e = extent.value_or(d.extent());
  if (d.lattice() || !e.isGlobal() || d.latitude().size() < 2) return caps;
  const std::vector<double> t = rowPositions(gridPlacement(d, extent));
  const double height = e.heightRadians();
  const double southCell = (t[1] - t[0]) * height;
  const double northCell = (t[t.size() - 1] - t[t.size() - 2]) * height;
  // Short of the pole (a row on it needs nothing), by at most one cell (with rounding slack).
  const double southGap = e.southRadians() + 0.5 * geo::kPi;
  const double northGap = 0.5 * geo::kPi - e.northRadians();
  constexpr double kOnPole = 1e-9;  // radians: 6 mm on the ground
  caps.south = southGap > kOnPole && southGap <= southCell * (1.0 + 1e-6);
  caps.north = northGap > kOnPole && northGap <= northCell * (1.0 + 1e-6);
  return caps;
}

data::Field closePoles(const data::Field& f, PolarCaps caps) {
  if (caps.count() == 0) return f;
  data::Field out{f.nx, f.ny + caps.count(), f.nz, {}};
  if (f.heights)  // a column's levels on a closed pole: the ring mean of the edge row's
    out.heights = std::make_shared<const std::vector<float>>(
        closePoles(data::Field{f.nx, f.ny, f.nz, *f.heights}, caps).values);
  out.values.resize(out.nx * out.ny * out.nz);
  const std::size_t first = caps.south ? 1 : 0;
  for (std::size_t k = 0; k < f.nz; ++k) {
    auto row = [&](std::size_t j) { return f.values.data() + f.nx * (j + f.ny * k); };
    float* dst = out.values.data() + out.nx * out.ny * k;
    std::copy(row(0), row(0) + f.nx * f.ny, dst + out.nx * first);
    auto ringMean = [&](const float* r) {
      double sum = 0.0;
      std::size_t valid = 0;
      for (std::size_t i = 0; i < f.nx; ++i)
        if (std::isfinite(r[i])) {
          sum += double(r[i]);
          ++valid;
        }
      return 2 * valid >= f.nx && valid > 0 ? float(sum / double(valid))
                                            : std::numeric_limits<float>::quiet_NaN();
    };
    if (caps.south) std::fill(dst, dst + out.nx, ringMean(row(0)));
    if (caps.north) {
      float* top = dst + out.nx * (out.ny - 1);
      std::fill(top, top + out.nx, ringMean(row(f.ny - 1)));
    }
  }
  return out;
}

std::shared_ptr<const std::vector<float>> groundFor(const data::Dataset& d, PolarCaps caps) {
  if (d.groundHeight().empty()) return nullptr;
  const std::size_t nx = d.longitude().size(), ny = d.latitude().size();
  // A closed pole's row stands on the ring mean of its edge row.
  return std::make_shared<const std::vector<float>>(
      caps.count() > 0 ? closePoles({nx, ny, 1, d.groundHeight()}, caps).values : d.groundHeight());
}

VolumePlacement placementFor(const data::Dataset& d, const std::optional<geo::GeoExtent>& extent,
                             PolarCaps caps) {
  VolumePlacement p = gridPlacement(d, extent);
  if (caps.count() > 0) {
    const geo::GeoExtent e = p.extent;
    const double south = caps.south ? -0.5 * geo::kPi : e.southRadians();
    const double north = caps.north ? 0.5 * geo::kPi : e.northRadians();
    std::vector<double> positions;
    positions.reserve(p.ny + caps.count());
    if (caps.south) positions.push_back(0.0);
    for (double t : rowPositions(p))
      positions.push_back((e.southRadians() + t * e.heightRadians() - south) / (north - south));
    if (caps.north) positions.push_back(1.0);
    const double west = geo::degrees(e.westRadians());
    p.extent = geo::GeoExtent::fromDegrees(west, geo::degrees(south), west + 360.0,
                                           geo::degrees(north))
                   .value();
    p.ny = positions.size();
    p.axes[1] = AxisMap(std::move(positions), false);
  }
  return p;
}

namespace {

// The values a transfer function's range defaults to: @p own(), the default range of the values
// the surface shows (the step's valid range where none are valid), or the steps' whole valid
// range where the request says so. Unused where a range is asked for.
template <typename OwnRange>
ValueRange shownRange(const TransferRequest& t, const VolumeSteps& steps, OwnRange own) {
  if (t.range || t.defaultRange == TransferRequest::Default::WholeRange) return steps.normalization();
  const ValueRange r = own();
  return std::isfinite(r.min) ? r : steps.normalization();
}

// A slice asked for: at a height, a pressure level or above the ground, checked against the
// data's range; its colours over the values it shows.
Result<Slice> sliceFor(const SliceRequest& slice, const data::Dataset& d,
                       const data::Variable& variable, const VolumePlacement& p, PolarCaps caps,
                       const VolumeSteps& steps) {
  const auto& pressure = slice.pressureHpa;
  if (pressure && d.verticalKind() != data::VerticalKind::Pressure)
    return makeUsageError(fmt::format(
        "--slice-pressure {}: {}'s vertical axis is {}, not pressure; expected --slice HEIGHT_M",
        *pressure, d.source(), data::toString(d.verticalKind())));
  const double height =
      pressure ? data::pressureToAltitude(*pressure * 100.0) : slice.heightMeters;
  std::shared_ptr<const std::vector<float>> ground;
  if (slice.aboveGround) {
    if (d.groundHeight().empty())
      return makeUsageError(fmt::format(
          "--slice-agl {}: {} does not say where its ground is (expected data with a ground "
          "height, such as the synthetic Isabel's terrain); expected --slice HEIGHT_M",
          height, d.source()));
    auto g = groundFor(d, caps);
    const double lowest = double(*std::min_element(g->begin(), g->end()));
    if (!(height >= 0.0 && lowest + height <= p.topMeters))
      return makeUsageError(fmt::format(
          "--slice-agl {}: expected a height of 0 or more above the ground ({:.0f} m at its "
          "lowest) that stays below the data's top {:.0f} m",
          height, lowest, p.topMeters));
    ground = std::move(g);
  } else if (!(height >= p.bottomMeters && height <= p.topMeters)) {
    return makeUsageError(
        pressure ? fmt::format("--slice-pressure {}: expected a level within the data's (it "
                               "lies at {:.0f} m, the data at {:.0f} .. {:.0f} m)",
                               *pressure, height, p.bottomMeters, p.topMeters)
                 : fmt::format("--slice {}: expected a height within the data's {} .. {} m",
                               height, p.bottomMeters, p.topMeters));
  }
  if (!kSliceOpacityLimits.contains(slice.opacity))
    return makeUsageError(fmt::format("--slice-opacity {}: expected {} .. {}", slice.opacity,
                                      kSliceOpacityLimits.min, kSliceOpacityLimits.max));
  const TransferRequest colours = withDefaultPreset(slice.transfer);
  const ValueRange shown = shownRange(colours, steps, [&] {
    return defaultRange(sliceValues(*steps.current, p, height, ground.get()));
  });
  auto sliceTf = makeTransfer(colours, variable, shown, "--slice-tf");
  if (!sliceTf) return sliceTf.error();
  return Slice{height, slice.opacity, std::move(sliceTf.value()), slice.pressureHpa,
               std::move(ground)};
}

// A section asked for: its path must cross the data; its colours over the values along it.
Result<Section> sectionFor(const SectionRequest& section, const data::Variable& variable,
                           const VolumePlacement& p, const VolumeSteps& steps) {
  auto samples = samplePath(section.points, p);
  if (!samples) return makeUsageError(section.pathOption + ": " + samples.error().message);
  if (!pathTouchesExtent(samples.value(), p))
    return makeUsageError(fmt::format(
        "{} '{}': the path does not cross the data's extent {}; expected points on or "
        "across it",
        section.pathOption, formatSectionPoints(section.points),
        p.extent.toString()));
  if (!kSliceOpacityLimits.contains(section.opacity))
    return makeUsageError(fmt::format("--section-opacity {}: expected {} .. {}", section.opacity,
                                      kSliceOpacityLimits.min, kSliceOpacityLimits.max));
  const TransferRequest colours = withDefaultPreset(section.transfer);
  const ValueRange shown = shownRange(colours, steps, [&] {
    return defaultRange(sectionValues(*steps.current, p, samples.value()));
  });
  auto sectionTf = makeTransfer(colours, variable, shown, section.coloursOption);
  if (!sectionTf) return sectionTf.error();
  return Section{section.points, std::move(sectionTf.value()), section.opacity};
}

}  // namespace

Status resolveDate(VolumeRequest& request, const data::Dataset& dataset) {
  if (request.date.empty()) return Ok{};
  auto step = data::stepOfDate(dataset, request.date);
  if (!step) return step.error();
  request.time = step.value();
  request.date.clear();
  return Ok{};
}

Result<LoadedVolume> loadVolume(std::shared_ptr<const data::Dataset> dataset,
                                const VolumeRequest& asked, const data::StepCacheBase::Options& stream) {
  assert(dataset);
  const data::Dataset& d = *dataset;
  VolumeRequest r = asked;
  if (auto s = resolveDate(r, d); !s) return s.error();
  auto variable = d.variable(r.variable);
  if (!variable) return makeUsageError("--var: " + variable.error().message);
  const std::size_t steps = d.time().size();
  if (r.time > double(steps - 1))
    return makeUsageError(
        fmt::format("--time {}: {} has steps 0..{}", r.time, d.source(), steps - 1));
  LoadedVolume out;
  out.stream = std::make_shared<StepStream>(
      dataset, r.variable, stream, r.closePoles ? polarCapsFor(d, r.extent) : PolarCaps{});
  const auto step = std::size_t(std::floor(r.time));
  const double fraction = r.time - double(step);
  auto drawn = stepsAt(*out.stream, r.time);
  if (!drawn) return drawn.error();
  out.steps = std::move(drawn.value());
  out.variable = r.variable;
  out.time = r.time;
  out.units = variable.value()->units;
  out.timeLabel = step < d.timeLabels().size() ? d.timeLabels()[step] : std::to_string(step);
  if (out.steps.next)
    out.timeLabel += fmt::format(" + {:.2f} of {}", fraction, d.timeLabels()[step + 1]);
  out.format = r.format;
  out.quantizationError =
      out.steps.current->quantizationError(out.format, out.steps.normalization());
  // The volume's colours over the values of the step shown (transfer_defaults.hpp).
  const ValueRange shown =
      shownRange(r.transfer, out.steps, [&] { return defaultRange(*out.steps.current); });
  auto tf = makeTransfer(r.transfer, *variable.value(), shown);
  if (!tf) return tf.error();
  out.transfer = std::move(tf.value());
  out.placement = placementFor(d, r.extent, out.stream->caps());
  assert(out.placement.nx == out.steps.current->nx() && out.placement.ny == out.steps.current->ny() &&
         out.placement.nz == out.steps.current->nz());
  out.rayCast = r.rayCast;
  if (r.slice) {
    auto slice = sliceFor(*r.slice, d, *variable.value(), out.placement, out.stream->caps(),
                          out.steps);
    if (!slice) return slice.error();
    out.slice = std::move(slice.value());
  }
  if (r.section) {
    auto section = sectionFor(*r.section, *variable.value(), out.placement, out.steps);
    if (!section) return section.error();
    out.section = std::move(section.value());
  }
  return out;
}

}  // namespace atmo::volume
