#include "atmoglobe/volume/volume_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cassert>
#include <cmath>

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

std::size_t preparedBytes(const PreparedVolume& v) {
  // Values and validity; the per-layer bricks are small beside them.
  return (v.values().size() + v.validity().size()) * sizeof(float);
}

}  // namespace

VolumePlacement placementFor(const data::Dataset& d, const std::optional<geo::GeoExtent>& extent) {
  VolumePlacement p;
  const geo::GeoExtent& e = d.extent();
  p.extent = extent.value_or(e);
  p.bottomMeters = d.vertical().values.front();
  p.topMeters = d.vertical().values.back();
  p.nx = d.longitude().size();
  p.ny = d.latitude().size();
  p.nz = d.vertical().size();
  // Non-uniform axes are sampled through lookup maps of normalised positions, relative to the
  // data's own extent (an extent override moves the grid, not the points within it).
  if (!d.longitude().uniform)
    p.axes[0] = axisMap(d.longitude(), e.isGlobal(), [&](double lon) {
      return e.longitudeOffsetRadians(lon) / e.widthRadians();
    });
  if (!d.latitude().uniform)
    p.axes[1] = axisMap(d.latitude(), false, [&](double lat) {
      return (lat - e.southRadians()) / e.heightRadians();
    });
  const double bottom = p.bottomMeters, span = p.topMeters - p.bottomMeters;
  if (!d.vertical().uniform)
    p.axes[2] = axisMap(d.vertical(), false, [&](double z) { return (z - bottom) / span; });
  return p;
}

std::string defaultTransferName(const std::string& variable) {
  if (variable == "QCLOUD" || variable == "QICE" || variable == "QSNOW" || variable == "CLOUD")
    return "cloud";
  if (variable == "P" || variable == "W" || variable == "U" || variable == "V") return "diverging";
  if (variable == "TC") return "thermal";
  return "viridis";
}

Result<TransferFunction> makeTransfer(const TransferRequest& r, const std::string& variable,
                                      ValueRange valid) {
  const std::string preset = r.preset.empty() ? defaultTransferName(variable) : r.preset;
  double lo = valid.min, hi = valid.max;
  if (r.file.empty() && preset == "diverging") {
    const double m = std::max(std::abs(lo), std::abs(hi));
    lo = -m;
    hi = m;
  }
  if (!(lo < hi)) hi = lo + 1.0;  // a constant field: any non-empty range shows it
  if (r.range) {
    lo = r.range->min;
    hi = r.range->max;
  }
  auto tf = !r.json.empty()   ? TransferFunction::parse(r.json, lo, hi, "state transfer_function")
            : !r.file.empty() ? TransferFunction::load(r.file, lo, hi)
                              : TransferFunction::preset(preset, lo, hi);
  // An unknown preset is a bad --tf; a file that cannot be read is bad data.
  if (!tf) return r.json.empty() && r.file.empty() ? makeUsageError("--tf: " + tf.error().message)
                                                   : tf.error();
  // A range asked for wins over one a file names.
  if (r.range) tf->setRange(lo, hi);
  return tf;
}

StepStream::StepStream(std::shared_ptr<const data::Dataset> dataset, const std::string& variable,
                       Options options)
    : StepCache<PreparedVolume>(
          dataset->time().size(),
          [d = dataset](const std::string& var, std::size_t step) -> Result<Loaded> {
            auto field = d->readStep(var, step);
            if (!field) return field.error();
            auto prepared = PreparedVolume::prepare(
                std::move(field.value()), fmt::format("{} {} step {}", d->source(), var, step));
            if (!prepared) return prepared.error();
            auto shared = std::make_shared<const PreparedVolume>(std::move(prepared.value()));
            const std::size_t bytes = preparedBytes(*shared);
            return Loaded{std::move(shared), bytes};
          },
          options),
      dataset_(std::move(dataset)) {
  setVariable(variable);
}

std::optional<VolumeSteps> tryStepsAt(StepStream& stream, double time, int direction) {
  const std::size_t steps = std::max<std::size_t>(stream.stepCount(), 1);
  auto s0 = std::size_t(std::floor(time));
  if (s0 >= steps) s0 = steps - 1;
  const double fraction = time - double(s0);
  stream.setCurrent(s0, direction);
  VolumeSteps out;
  out.current = stream.tryGet(s0);
  if (fraction > 1e-6) {
    out.next = stream.tryGet((s0 + 1) % steps);
    out.fraction = fraction;
  }
  if (!out.current || (fraction > 1e-6 && !out.next)) return std::nullopt;
  return out;
}

Result<LoadedVolume> loadVolume(std::shared_ptr<const data::Dataset> dataset,
                                const VolumeRequest& r, const data::StepCacheBase::Options& stream) {
  assert(dataset);
  const data::Dataset& d = *dataset;
  auto variable = d.variable(r.variable);
  if (!variable) return makeUsageError("--var: " + variable.error().message);
  const std::size_t steps = d.time().size();
  if (r.time > double(steps - 1))
    return makeUsageError(
        fmt::format("--time {}: {} has steps 0..{}", r.time, d.source(), steps - 1));
  LoadedVolume out;
  out.stream = std::make_shared<StepStream>(dataset, r.variable, stream);
  const auto step = std::size_t(std::floor(r.time));
  const double fraction = r.time - double(step);
  out.stream->setCurrent(step);
  auto current = out.stream->get(step);
  if (!current) return current.error();
  out.steps.current = current.value();
  if (fraction > 0.0) {
    auto next = out.stream->get(step + 1);
    if (!next) return next.error();
    out.steps.next = next.value();
    out.steps.fraction = fraction;
  }
  out.variable = r.variable;
  out.units = variable.value()->units;
  out.timeLabel = step < d.timeLabels().size() ? d.timeLabels()[step] : std::to_string(step);
  if (out.steps.next)
    out.timeLabel += fmt::format(" + {:.2f} of {}", fraction, d.timeLabels()[step + 1]);
  out.format = r.format;
  out.quantizationError =
      out.steps.current->quantizationError(out.format, out.steps.normalization());
  auto tf = makeTransfer(r.transfer, r.variable, out.steps.normalization());
  if (!tf) return tf.error();
  out.transfer = std::move(tf.value());
  out.placement = placementFor(d, r.extent);
  assert(out.placement.nx == out.steps.current->nx() && out.placement.ny == out.steps.current->ny() &&
         out.placement.nz == out.steps.current->nz());
  out.rayCast = r.rayCast;
  return out;
}

}  // namespace atmo::volume
