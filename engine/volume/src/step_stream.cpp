#include "atmoglobe/volume/step_stream.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

namespace atmo::volume {

StepStream::StepStream(std::shared_ptr<const data::Dataset> dataset, const std::string& variable,
                       Options options, PolarCaps caps)
    : StepCache<PreparedVolume>(
          dataset->time().size(),
          [d = dataset, caps](const std::string& var, std::size_t step) -> Result<Loaded> {
            auto field = d->readStep(var, step);
            if (!field) return field.error();
            if (caps.count() > 0) field = closePoles(field.value(), caps);
            auto prepared = PreparedVolume::prepare(
                std::move(field.value()), fmt::format("{} {} step {}", d->source(), var, step));
            if (!prepared) return prepared.error();
            auto shared = std::make_shared<const PreparedVolume>(std::move(prepared.value()));
            const std::size_t bytes = shared->bytes();
            return Loaded{std::move(shared), bytes};
          },
          options),
      dataset_(std::move(dataset)),
      caps_(caps) {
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

Result<VolumeSteps> stepsAt(StepStream& stream, double time) {
  const auto step = std::size_t(std::floor(time));
  const double fraction = time - double(step);
  stream.setCurrent(step);
  VolumeSteps out;
  auto current = stream.get(step);
  if (!current) return current.error();
  out.current = current.value();
  if (fraction > 0.0 && step + 1 < stream.dataset().time().size()) {
    auto next = stream.get(step + 1);
    if (!next) return next.error();
    out.next = next.value();
    out.fraction = fraction;
  }
  return out;
}

}  // namespace atmo::volume
