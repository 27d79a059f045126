#include "atmoglobe/volume/step_delivery.hpp"

#include <cmath>

namespace atmo::volume {

bool differs(const VolumeSteps& shown, const VolumeSteps& ready) {
  return ready.current != shown.current || ready.next != shown.next ||
         std::abs(ready.fraction - shown.fraction) > 1e-9;
}

StepDelivery deliveryOf(const VolumeSteps& shown, const VolumePlacement& shownGrid,
                        const VolumeSteps& ready, bool newVariable, bool newFormat) {
  const PreparedVolume& p = *ready.current;
  const bool sameGrid =
      shown.current && shownGrid.nx == p.nx() && shownGrid.ny == p.ny() && shownGrid.nz == p.nz();
  const bool other = differs(shown, ready);
  if (sameGrid && !newVariable && !newFormat && other) return StepDelivery::Stage;
  if (other || newFormat) return StepDelivery::Upload;
  return StepDelivery::None;
}

std::size_t stepAfterPair(double time, std::size_t steps) {
  return (std::size_t(std::floor(time)) + 2) % steps;
}

}  // namespace atmo::volume
