// The synthetic global model (data/global.hpp): large-scale cloud regimes and grid-scale
// detail on a global grid of any size, each level generated on demand.
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "atmoglobe/core/large_buffer.hpp"
#include "atmoglobe/data/global.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::data::global {

namespace {

enum class Var { QCLOUD, T };

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
// 1 between z0 and z1 (km), easing in and out over half a kilometre.
double layer(double z, double z0, double z1) {
  return smoothstep(z0, z0 + 0.5, z) * (1.0 - smoothstep(z1 - 0.5, z1, z));
}
double gauss(double x) { return x * x > 81.0 ? 0.0 : std::exp(-x * x); }

// A lattice value in −1..1 from a hash of (octave, I, J, K, step): splitmix64's finaliser.
float latticeValue(int octave, std::size_t i, std::size_t j, std::size_t k, std::size_t step) {
  std::uint64_t h = (std::uint64_t(octave) << 60) ^ (std::uint64_t(step) << 52) ^
                    (std::uint64_t(k) << 40) ^ (std::uint64_t(j) << 20) ^ std::uint64_t(i);
  h ^= h >> 30;
  h *= 0xBF58476D1CE4E5B9ull;
  h ^= h >> 27;
  h *= 0x94D049BB133111EBull;
  h ^= h >> 31;
  return float(double(h >> 11) * 0x1.0p-53 * 2.0 - 1.0);
}

// Value noise of one wavelength (cells) in index space at one level: its lattice planes below
// and above the level, bilinear across, linear between them. The lattice wraps round in x, so
// the noise is seamless across the grid's seam.
class NoiseLevel {
 public:
  NoiseLevel(int octave, std::size_t wavelength, std::size_t nx, std::size_t ny, std::size_t k,
             std::size_t step)
      : lambda_(wavelength), lx_((nx + wavelength - 1) / wavelength), ly_(ny / wavelength + 2) {
    const std::size_t kk = k / wavelength;
    tz_ = float(double(k % wavelength) / double(wavelength));
    for (int p = 0; p < 2; ++p) {
      planes_[p].resize(lx_ * ly_);
      for (std::size_t j = 0; j < ly_; ++j)
        for (std::size_t i = 0; i < lx_; ++i)
          planes_[p][i + lx_ * j] = latticeValue(octave, i, j, kk + std::size_t(p), step);
    }
  }
  float at(std::size_t i, std::size_t j) const {
    const std::size_t ii = i / lambda_, jj = j / lambda_;
    const std::size_t i1 = ii + 1 == lx_ ? 0 : ii + 1;
    const float tx = float(i % lambda_) / float(lambda_), ty = float(j % lambda_) / float(lambda_);
    float v[2];
    for (int p = 0; p < 2; ++p) {
      const std::vector<float>& l = planes_[p];
      const float s = l[ii + lx_ * jj] + tx * (l[i1 + lx_ * jj] - l[ii + lx_ * jj]);
      const float n =
          l[ii + lx_ * (jj + 1)] + tx * (l[i1 + lx_ * (jj + 1)] - l[ii + lx_ * (jj + 1)]);
      v[p] = s + ty * (n - s);
    }
    return v[0] + tz_ * (v[1] - v[0]);
  }

 private:
  std::size_t lambda_, lx_, ly_;
  float tz_ = 0.0f;
  std::vector<float> planes_[2];
};

class SyntheticGlobal final : public Dataset {
 public:
  explicit SyntheticGlobal(const GridSize& g) : grid_(g) {
    source_ = "synthetic:global";
    lon_.name = "lon";
    lon_.units = "rad";
    for (std::size_t i = 0; i < g.nx; ++i)
      lon_.values.push_back(geo::radians(-180.0 + 360.0 * double(i) / double(g.nx)));
    lon_.classify();
    lon_.wraps = true;
    lat_.name = "lat";
    lat_.units = "rad";
    for (std::size_t j = 0; j < g.ny; ++j)
      lat_.values.push_back(geo::radians(-90.0 + 180.0 * (double(j) + 0.5) / double(g.ny)));
    lat_.classify();
    vertical_.name = "altitude";
    vertical_.units = "m";
    for (std::size_t k = 0; k < g.nz; ++k)
      vertical_.values.push_back(kTopMeters * double(k) / double(g.nz - 1));
    vertical_.classify();
    verticalKind_ = VerticalKind::Height;
    time_.name = "time";
    time_.units = "s";
    for (std::size_t s = 0; s < kSteps; ++s) {
      time_.values.push_back(double(s) * 6.0 * 3600.0);
      timeLabels_.push_back(fmt::format("+{:02}h", 6 * s));
    }
    time_.classify();
    const double halfRow = 90.0 / double(g.ny);
    extent_ = geo::GeoExtent::fromDegrees(-180.0, -90.0 + halfRow, 180.0, 90.0 - halfRow).value();
    variables_ = {{"QCLOUD",
                   "cloud water mixing ratio",
                   "kg/kg",
                   {"time", "altitude", "lat", "lon"},
                   0.0,
                   1.5e-3,
                   "none missing",
                   ""},
                  {"T",
                   "air temperature",
                   "K",
                   {"time", "altitude", "lat", "lon"},
                   180.0,
                   310.0,
                   "none missing",
                   ""}};
  }

  Result<Field> readStep(const std::string& name, std::size_t step) const override {
    return readLevels(name, step, 0, grid_.nz);
  }

  Result<Field> readLevels(const std::string& name, std::size_t step, std::size_t first,
                           std::size_t count) const override {
    auto v = variable(name);
    if (!v) return v.error();
    if (auto s = checkLevels(step, first, count); !s) return s.error();
    const Var which = v.value()->name == "T" ? Var::T : Var::QCLOUD;
    const std::size_t nx = grid_.nx, ny = grid_.ny, plane = nx * ny;
    const Regimes r = regimes(step);
    Field f{nx, ny, count, reusableFloats(plane * count)};  // every value written
    tbb::parallel_for(tbb::blocked_range<std::size_t>(first, first + count), [&](const auto& ks) {
      for (std::size_t k = ks.begin(); k != ks.end(); ++k)
        generateLevel(which, step, k, r, f.values.data() + (k - first) * plane);
    });
    return f;
  }

 private:
  // The regimes' horizontal weights at one step (nx·ny each).
  struct Regimes {
    std::vector<float> itcz, tracks, stratocumulus, temperature;
  };

  Regimes regimes(std::size_t step) const {
    const std::size_t nx = grid_.nx, ny = grid_.ny;
    Regimes r;
    for (auto* v : {&r.itcz, &r.tracks, &r.stratocumulus, &r.temperature}) v->resize(nx * ny);
    const double t = double(step);
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, ny), [&](const auto& rows) {
      for (std::size_t j = rows.begin(); j != rows.end(); ++j) {
        const double latDeg = geo::degrees(lat_.values[j]);
        for (std::size_t i = 0; i < nx; ++i) {
          const double lon = lon_.values[i], lonDeg = geo::degrees(lon);
          const double itczLat = 5.0 + 4.0 * std::sin(2.0 * lon + 0.3 * t);
          const double itcz =
              gauss((latDeg - itczLat) / 6.0) * (0.6 + 0.4 * std::cos(3.0 * lon - 0.5 * t));
          double tracks = 0.0;
          for (const double side : {-1.0, 1.0}) {
            const double c = side * (45.0 + 5.0 * std::sin(3.0 * lon - 0.4 * t));
            tracks +=
                gauss((latDeg - c) / 8.0) * (0.5 + 0.5 * std::cos(5.0 * lon - 0.8 * t + side));
          }
          double sc = 0.0;
          for (const double basin : {-120.0, -20.0, 80.0}) {
            const double d = std::remainder(lonDeg - basin - 4.0 * t, 360.0);
            sc += gauss(d / 25.0);
          }
          sc *= gauss((std::abs(latDeg) - 20.0) / 6.0);
          const std::size_t p = i + nx * j;
          r.itcz[p] = float(itcz);
          r.tracks[p] = float(tracks);
          r.stratocumulus[p] = float(sc);
          const double s = std::sin(lat_.values[j]);
          r.temperature[p] = float(288.0 - 40.0 * s * s +
                                   3.0 * std::cos(5.0 * lon - 0.8 * t) * std::cos(lat_.values[j]));
        }
      }
    });
    return r;
  }

  void generateLevel(Var which, std::size_t step, std::size_t k, const Regimes& r,
                     float* out) const {
    const std::size_t nx = grid_.nx, ny = grid_.ny;
    const double zKm = vertical_.values[k] / 1000.0;
    const NoiseLevel fine(0, 2, nx, ny, k, step), coarse(1, 8, nx, ny, k, step);
    if (which == Var::T) {
      // 6.5 K/km to the tropopause at 11 km, isothermal above (the standard atmosphere's).
      const float lapse = float(6.5 * std::min(zKm, 11.0));
      for (std::size_t j = 0; j < ny; ++j)
        for (std::size_t i = 0; i < nx; ++i) {
          const std::size_t p = i + nx * j;
          out[p] = r.temperature[p] - lapse + fine.at(i, j) + 0.5f * coarse.at(i, j);
        }
      return;
    }
    const float pI = float(0.8e-3 * layer(zKm, 1.0, 14.0));
    const float pT = float(0.5e-3 * layer(zKm, 1.0, 9.0));
    const float pS = float(0.3e-3 * layer(zKm, 0.5, 2.0));
    constexpr float kThreshold = 0.05e-3f;  // clear air below it: cloud is sparse
    for (std::size_t j = 0; j < ny; ++j)
      for (std::size_t i = 0; i < nx; ++i) {
        const std::size_t p = i + nx * j;
        const float base = pI * r.itcz[p] + pT * r.tracks[p] + pS * r.stratocumulus[p];
        const float q = base * (1.0f + 0.6f * fine.at(i, j) + 0.4f * coarse.at(i, j)) - kThreshold;
        out[p] = std::max(q, 0.0f);
      }
  }

  GridSize grid_;
};

}  // namespace

std::unique_ptr<Dataset> openSynthetic(const GridSize& grid) {
  return std::make_unique<SyntheticGlobal>(grid);
}

}  // namespace atmo::data::global
