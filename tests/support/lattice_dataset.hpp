#pragma once
// A storm on a cone's lattice (geo/lattice.hpp), in memory: a Lambert conformal or polar
// stereographic plane, nodes evenly spaced on it about a chosen centre, 0..15 km, the field of
// tests/support/rotated_dataset.hpp laid on the lattice's own normalised (u, v) (x = −10..10,
// y = −8..8), so its cells and shear have edges the march must get right wherever it crosses
// the lattice's curved lines.
#include <cmath>
#include <cstddef>
#include <string>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/geo/lattice.hpp"
#include "field_dataset.hpp"
#include "rotated_dataset.hpp"

namespace atmo::test {

class LatticeStorm final : public FieldDataset {
 public:
  /** @p centreLonDeg, @p centreLatDeg: the lattice's middle node; @p widthKm × @p heightKm on
   * the plane. */
  LatticeStorm(const geo::MapProjection& projection, double centreLonDeg, double centreLatDeg,
               double widthKm, double heightKm, std::size_t nx, std::size_t ny, std::size_t nz) {
    source_ = std::string("lattice-storm (") + projection.name() + ")";
    const auto c = projection.forward({geo::radians(centreLonDeg), geo::radians(centreLatDeg)});
    for (std::size_t i = 0; i < nx; ++i)
      lon_.values.push_back(c.x + 1000.0 * widthKm * (double(i) / double(nx - 1) - 0.5));
    for (std::size_t j = 0; j < ny; ++j)
      lat_.values.push_back(c.y + 1000.0 * heightKm * (double(j) / double(ny - 1) - 0.5));
    for (std::size_t k = 0; k < nz; ++k) vertical_.values.push_back(15000.0 * double(k) / double(nz - 1));
    lon_.classify();
    lat_.classify();
    vertical_.classify();
    lon_.name = "projection_x_coordinate";
    lat_.name = "projection_y_coordinate";
    lon_.units = lat_.units = "m";
    time_.values = {0.0};
    timeLabels_ = {"t0"};
    latticeProjection_ = projection;
    extent_ = lattice()->geographicBounds();
    variables_ = {{"q", "cloud", "1", {"time", "z", "y", "x"}, 0.0, 1.0, "", ""}};
  }

 private:
  float pointValue(std::size_t i, std::size_t j, std::size_t k, std::size_t) const override {
    return float(RotatedStorm::value(-10.0 + 20.0 * double(i) / double(lon_.size() - 1),
                                     -8.0 + 16.0 * double(j) / double(lat_.size() - 1),
                                     vertical_.values[k]));
  }
};

}  // namespace atmo::test
