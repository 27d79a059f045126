#include "atmoglobe/volume/field_source.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/volume/transfer_defaults.hpp"

namespace atmo::volume {

namespace {

Result<std::shared_ptr<const std::vector<float>>> readValues(const data::Dataset& d,
                                                             const std::string& variable,
                                                             std::size_t step) {
  auto field = d.readStep(variable, step);
  if (!field) return field.error();
  if (field->nz != 1 || field->nx != d.longitude().size() || field->ny != d.latitude().size())
    return makeError(fmt::format("{}: '{}' step {} holds {}x{}x{} values; expected {}x{}x1",
                                 d.source(), variable, step, field->nx, field->ny, field->nz,
                                 d.longitude().size(), d.latitude().size()));
  return std::make_shared<const std::vector<float>>(std::move(field->values));
}

Status checkTime(const data::Dataset& d, double time) {
  const std::size_t steps = d.time().size();
  if (std::isfinite(time) && time >= 0.0 && time <= double(steps - 1)) return Ok{};
  return makeUsageError(fmt::format("--time {}: {} has {} step(s); expected 0 .. {}", time,
                                    d.source(), steps, steps - 1));
}

}  // namespace

Result<bool> moveField(LoadedField& f, double time) {
  if (auto s = checkTime(*f.dataset, time); !s) return s.error();
  const auto last = f.dataset->time().size() - 1;
  const auto step = std::min(std::size_t(std::floor(time)), last);
  const std::size_t next = std::min(step + 1, last);
  f.time = time;
  f.blend = time - double(step);
  if (f.step && step == f.stepIndex && next == f.nextIndex) return false;
  // Keep a step already read (playback moves one step: the old next is the new step).
  std::shared_ptr<const std::vector<float>> a, b;
  for (const auto& [index, values] : {std::pair{f.stepIndex, f.step}, {f.nextIndex, f.next}}) {
    if (values && index == step) a = values;
    if (values && index == next) b = values;
  }
  if (!a) {
    auto read = readValues(*f.dataset, f.variable, step);
    if (!read) return read.error();
    a = read.value();
  }
  if (!b) {
    if (next == step) {
      b = a;
    } else {
      auto read = readValues(*f.dataset, f.variable, next);
      if (!read) return read.error();
      b = read.value();
    }
  }
  f.stepIndex = step;
  f.nextIndex = next;
  f.step = std::move(a);
  f.next = std::move(b);
  return true;
}

Result<LoadedField> loadField(std::shared_ptr<const data::Dataset> surface,
                              const FieldRequest& request, double time) {
  LoadedField f;
  f.variable = request.variable.empty() ? data::defaultVariable(*surface) : request.variable;
  auto variable = surface->variable(f.variable);
  if (!variable) return makeUsageError("--field: " + variable.error().message);
  f.units = variable.value()->units;
  f.longName = variable.value()->longName;
  f.grid = data::SurfaceGrid::of(*surface);
  f.opacity = std::clamp(request.opacity, 0.0, 1.0);
  f.dataset = std::move(surface);
  if (auto moved = moveField(f, time); !moved) return moved.error();
  auto tf = makeTransfer(request.transfer, *variable.value(),
                         defaultRange(percentileSample(*f.step)), "--field-tf");
  if (!tf) return tf.error();
  f.transfer = std::move(tf.value());
  return f;
}

Result<ValueRange> defaultFieldRange(const LoadedField& f) {
  auto variable = f.dataset->variable(f.variable);
  if (!variable) return variable.error();
  auto tf = makeTransfer(TransferRequest{}, *variable.value(),
                         defaultRange(percentileSample(*f.step)), "--field-tf");
  if (!tf) return tf.error();
  return ValueRange{tf->minValue(), tf->maxValue()};
}

}  // namespace atmo::volume
