// The built-in synthetic Isabel: an analytic hurricane on the Isabel grid. Deterministic (no
// random numbers), each step generated on demand in parallel over levels. The structure follows
// textbook hurricane anatomy: a Holland (1980) wind profile with an outward-sloping eyewall, a
// clear eye with weak subsidence, eyewall updrafts, two spiral rain bands, a warm core aloft,
// boundary-layer inflow and upper-level outflow under an anvil, moving north-north-west to
// landfall on the North Carolina coast at hour 36 and weakening inland.
#include <fmt/format.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <algorithm>
#include <cmath>
#if defined(__SSE__)
#include <xmmintrin.h>
#endif

#include "atmoglobe/core/large_buffer.hpp"
#include "atmoglobe/data/isabel.hpp"

namespace atmo::data::isabel {

namespace {

constexpr double kKmPerDeg = geo::kEarthRadiusMeters * geo::kPi / 180.0 / 1000.0;

enum class Var { QCLOUD, QGRAUP, QICE, QRAIN, QSNOW, QVAPOR, CLOUD, PRECIP, P, TC, U, V, W, SPEED };

const std::vector<VariableInfo> kVariables = {
    {"QCLOUD", "cloud water mixing ratio", "kg/kg", 0.0, 0.00332},
    {"QGRAUP", "graupel mixing ratio", "kg/kg", 0.0, 0.01638},
    {"QICE", "cloud ice mixing ratio", "kg/kg", 0.0, 0.00099},
    {"QRAIN", "rain mixing ratio", "kg/kg", 0.0, 0.01132},
    {"QSNOW", "snow mixing ratio", "kg/kg", 0.0, 0.00135},
    {"QVAPOR", "water vapour mixing ratio", "kg/kg", 0.0, 0.02368},
    {"CLOUD", "total cloud (QCLOUD + QICE)", "kg/kg", 0.0, 0.00332},
    {"PRECIP", "total precipitation (QRAIN + QSNOW + QGRAUP)", "kg/kg", 0.0, 0.01672},
    {"P", "pressure perturbation", "Pa", -5471.86, 3225.43},
    {"TC", "temperature", "degC", -83.00, 31.52},
    {"U", "eastward wind", "m/s", -79.47, 85.18},
    {"V", "northward wind", "m/s", -76.03, 82.95},
    {"W", "upward wind", "m/s", -9.06, 28.61},
    {"SPEED", "wind speed", "m/s", 0.0, 90.0},
};

double smoothstep(double e0, double e1, double x) {
  const double t = std::clamp((x - e0) / (e1 - e0), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}
// 1 between z0 and z1 (km), easing in over 1 km and out over 2 km.
double layer(double z, double z0, double z1) {
  return smoothstep(z0, z0 + 1.0, z) * (1.0 - smoothstep(z1 - 2.0, z1, z));
}
// exp(−x²), exactly 0 beyond |x| = 9: no time on (slow) denormal results far from the storm.
double gauss(double x) { return x * x > 81.0 ? 0.0 : std::exp(-x * x); }

// Grid-scale detail (docs/DATA.md): value noise in index space, so that its structure is a
// few cells wide on any grid. Octaves of wavelength 2, 4, 8, 16 and 32 cells, amplitudes
// proportional to λ^(1/3) (the k^−5/3 spectrum of turbulent kinetic energy), normalised so the
// sum stays within −1..1; the lattice values come from a hash of (seed, step, octave, I, J, K).
class DetailNoise {
 public:
  static constexpr int kOctaves = 5;

  DetailNoise(std::uint32_t seed, const GridSize& grid) : seed_(seed), grid_(grid) {
    double sum = 0.0;
    for (int o = 0; o < kOctaves; ++o) sum += std::cbrt(double(2 << o));
    for (int o = 0; o < kOctaves; ++o) amplitude_[o] = std::cbrt(double(2 << o)) / sum;
  }

  // The noise of level @p k of step @p step at every (i, j), into @p out (nx·ny values).
  void level(std::size_t step, std::size_t k, std::vector<float>& out) const {
    const std::size_t nx = grid_.nx, ny = grid_.ny;
    out.assign(nx * ny, 0.0f);
    std::vector<float> lower, upper;
    for (int o = 0; o < kOctaves; ++o) {
      const std::size_t lambda = std::size_t(2) << o;
      const std::size_t lx = nx / lambda + 2, ly = ny / lambda + 2;
      const std::size_t kk = k / lambda;
      const double tz = fade(double(k % lambda) / double(lambda));
      lattice(step, o, kk, lx, ly, lower);
      lattice(step, o, kk + 1, lx, ly, upper);
      const float a = float(amplitude_[o]);
      for (std::size_t j = 0; j < ny; ++j) {
        const std::size_t jj = j / lambda;
        const double ty = fade(double(j % lambda) / double(lambda));
        for (std::size_t i = 0; i < nx; ++i) {
          const std::size_t ii = i / lambda;
          const double tx = fade(double(i % lambda) / double(lambda));
          const auto plane = [&](const std::vector<float>& p) {
            const double v00 = p[ii + lx * jj], v10 = p[ii + 1 + lx * jj];
            const double v01 = p[ii + lx * (jj + 1)], v11 = p[ii + 1 + lx * (jj + 1)];
            const double south = v00 + tx * (v10 - v00), north = v01 + tx * (v11 - v01);
            return south + ty * (north - south);
          };
          const double lo = plane(lower);
          out[i + nx * j] += a * float(lo + tz * (plane(upper) - lo));
        }
      }
    }
  }

 private:
  static double fade(double t) { return t * t * (3.0 - 2.0 * t); }

  // Lattice values in −1..1 of one lattice plane.
  void lattice(std::size_t step, int octave, std::size_t kk, std::size_t lx, std::size_t ly,
               std::vector<float>& out) const {
    out.resize(lx * ly);
    for (std::size_t j = 0; j < ly; ++j)
      for (std::size_t i = 0; i < lx; ++i) {
        std::uint64_t h = seed_ * 0x9E3779B97F4A7C15ull ^ (std::uint64_t(step) << 48) ^
                          (std::uint64_t(octave) << 40) ^ (std::uint64_t(kk) << 28) ^
                          (std::uint64_t(j) << 14) ^ std::uint64_t(i);
        // splitmix64's finaliser: every input bit reaches every output bit.
        h ^= h >> 30;
        h *= 0xBF58476D1CE4E5B9ull;
        h ^= h >> 27;
        h *= 0x94D049BB133111EBull;
        h ^= h >> 31;
        out[i + lx * j] = float(double(h >> 11) * 0x1.0p-53 * 2.0 - 1.0);
      }
  }

  std::uint64_t seed_;
  GridSize grid_;
  double amplitude_[kOctaves];
};

// Landfall at Drum Inlet, NC (34.9°N, 76.4°W) at hour 36, from the south-south-east.
constexpr double kStartLon = -70.5, kStartLat = 27.2;
constexpr double kLandfallLon = -76.4, kLandfallLat = 34.9, kLandfallHour = 36.0;

struct Storm {
  double lonDeg, latDeg;  // surface centre
  double vmax;            // m/s
  double pressureDrop;    // Pa at the centre, surface
  double rmwKm;           // radius of maximum wind at the surface
  double bandPhase;       // radians, rotation of the rain bands
  double envU, envV;      // steering flow, m/s
};

Storm stormAt(double hour) {
  Storm s;
  const double f = hour / kLandfallHour;
  s.lonDeg = kStartLon + (kLandfallLon - kStartLon) * f;
  s.latDeg = kStartLat + (kLandfallLat - kStartLat) * f;
  // Slow weakening over the ocean, exponential decay after landfall (Kaplan–DeMaria-like).
  s.vmax = hour <= kLandfallHour ? 64.0 - 0.1 * hour
                                 : (64.0 - 0.1 * kLandfallHour) *
                                       (0.26 + 0.74 * std::exp(-(hour - kLandfallHour) / 9.0));
  s.pressureDrop = 5300.0 * (s.vmax / 64.0) * (s.vmax / 64.0);
  s.rmwKm = 42.0 + 0.25 * hour;
  s.bandPhase = 0.35 * hour;
  const double seconds = kLandfallHour * 3600.0;
  s.envU = (kLandfallLon - kStartLon) * kKmPerDeg * 1000.0 *
           std::cos(geo::radians(0.5 * (kStartLat + kLandfallLat))) / seconds;
  s.envV = (kLandfallLat - kStartLat) * kKmPerDeg * 1000.0 / seconds;
  return s;
}

// The US East Coast, roughly: longitude of the shore at a latitude (linear between knots).
double coastLongitude(double latDeg) {
  static const double knots[][2] = {
      {23.7, -80.3}, {25.0, -80.2}, {27.0, -80.1}, {30.0, -81.4}, {32.0, -80.8}, {33.0, -79.2},
      {34.0, -77.9}, {34.9, -76.4}, {35.3, -75.5}, {36.0, -75.8}, {37.0, -76.0}, {38.0, -75.2},
      {39.0, -74.4}, {40.0, -74.0}, {40.6, -73.0}, {41.0, -72.0}, {41.7, -70.5}};
  const std::size_t n = std::size(knots);
  if (latDeg <= knots[0][0]) return knots[0][1];
  for (std::size_t i = 1; i < n; ++i) {
    if (latDeg <= knots[i][0]) {
      const double t = (latDeg - knots[i - 1][0]) / (knots[i][0] - knots[i - 1][0]);
      return knots[i - 1][1] + t * (knots[i][1] - knots[i - 1][1]);
    }
  }
  return knots[n - 1][1];
}

// Terrain height in metres: a coastal plain rising inland and the Appalachian ridge.
double terrainMeters(double lonDeg, double latDeg) {
  const double inland = coastLongitude(latDeg) - lonDeg;  // degrees west of the shore
  if (inland <= 0.0) return 0.0;
  // Distance to the ridge line (84.5°W 34°N → 75.5°W 41.7°N), in degrees of latitude.
  const double ax = -84.5, ay = 34.0, bx = -75.5, by = 41.7;
  const double c = std::cos(geo::radians(latDeg));
  const double px = (lonDeg - ax) * c, py = latDeg - ay, vx = (bx - ax) * c, vy = by - ay;
  const double t = std::clamp((px * vx + py * vy) / (vx * vx + vy * vy), 0.0, 1.0);
  const double ridge = std::hypot(px - t * vx, py - t * vy);
  const double plain = std::min(40.0 + 110.0 * inland, 400.0);
  return plain * smoothstep(0.0, 0.3, inland) +
         1100.0 * gauss(ridge / 1.1) * smoothstep(0.0, 1.0, inland);
}

class SyntheticIsabel final : public Dataset {
 public:
  SyntheticIsabel(const GridSize& grid, std::optional<std::uint32_t> detailSeed) : grid_(grid) {
    source_ = "synthetic:isabel";
    if (detailSeed) {
      detail_.emplace(*detailSeed, grid);
      source_ = fmt::format("synthetic:isabel:detail={}", *detailSeed);
    }
    fillAxes(grid, lon_, lat_, vertical_);
    verticalKind_ = VerticalKind::Height;
    time_.name = "time";
    time_.units = "s";
    for (std::size_t s = 0; s < kSteps; ++s) {
      time_.values.push_back(double(s + 1) * 3600.0);
      timeLabels_.push_back(fmt::format("hour {:02}", s + 1));
    }
    time_.classify();
    extent_ = geo::GeoExtent::fromDegrees(kWestDeg, kSouthDeg, kEastDeg, kNorthDeg).value();
    for (const auto& v : kVariables)
      variables_.push_back({v.name,
                            v.longName,
                            v.units,
                            {"time", "z", "y", "x"},
                            v.min,
                            v.max,
                            "NaN below the terrain (1.0e35 in raw files)",
                            ""});
    terrain_.resize(grid.nx * grid.ny);
    for (std::size_t j = 0; j < grid.ny; ++j)
      for (std::size_t i = 0; i < grid.nx; ++i)
        terrain_[i + grid.nx * j] =
            float(terrainMeters(geo::degrees(lon_.values[i]), geo::degrees(lat_.values[j])));
    groundMeters_ = terrain_;
    groundSource_ = "the synthetic terrain";
  }

  Result<Field> readStep(const std::string& name, std::size_t step) const override {
    auto v = variable(name);
    if (!v) return v.error();
    if (auto s = checkLevels(step, 0, grid_.nz); !s) return s.error();
    const Var which = Var(std::size_t(v.value() - variables_.data()));
    Field f{grid_.nx, grid_.ny, grid_.nz, zeroedFloats(grid_.nx * grid_.ny * grid_.nz)};
    const Storm storm = stormAt(double(step + 1));
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, grid_.nz), [&](const auto& range) {
#if defined(__SSE__)
      // Far from the storm products of Gaussians underflow; denormal arithmetic is ~100x slower
      // on x86, and values below 1e-38 mean nothing here. Flush-to-zero for this task only.
      const unsigned csr = _mm_getcsr();
      _mm_setcsr(csr | 0x8040u);  // FTZ | DAZ
#endif
      for (std::size_t k = range.begin(); k != range.end(); ++k)
        generateLevel(which, storm, step, k, f, k);
#if defined(__SSE__)
      _mm_setcsr(csr);
#endif
    });
    return f;
  }

  Result<Field> readLevels(const std::string& name, std::size_t step, std::size_t first,
                           std::size_t count) const override {
    auto v = variable(name);
    if (!v) return v.error();
    if (auto s = checkLevels(step, first, count); !s) return s.error();
    const Var which = Var(std::size_t(v.value() - variables_.data()));
    const Storm storm = stormAt(double(step + 1));
    const std::size_t plane = grid_.nx * grid_.ny;
    Field f{grid_.nx, grid_.ny, count, zeroedFloats(plane * count)};
    tbb::parallel_for(tbb::blocked_range<std::size_t>(first, first + count), [&](const auto& range) {
#if defined(__SSE__)
      const unsigned csr = _mm_getcsr();  // flush-to-zero, as in readStep
      _mm_setcsr(csr | 0x8040u);
#endif
      for (std::size_t k = range.begin(); k != range.end(); ++k)
        generateLevel(which, storm, step, k, f, k - first);
#if defined(__SSE__)
      _mm_setcsr(csr);
#endif
    });
    return f;
  }

 private:
  // Everything that depends on the level only, computed once per level.
  struct Level {
    double z;  // km
    double cLon, cLat, rm;
    double stormDepth, inflow, outflow, deep, bandLift;
    double cloudLayer, bandCloudLayer, iceLayer, rainLayer, snowLayer, graupelLayer;
    double anvilZ, warmCoreZ, pressureDecay, pressureAloftZ, envT, vapourZ;
  };

  Level level(const Storm& s, double zM) const {
    Level l;
    const double z = zM / 1000.0;
    l.z = z;
    // The eye tilts north-east with height and the eyewall slopes outward.
    const double tiltKm = 12.0 * std::min(z / 15.0, 1.0);
    l.cLon = s.lonDeg + tiltKm * 0.6 / (kKmPerDeg * std::cos(geo::radians(s.latDeg)));
    l.cLat = s.latDeg + tiltKm * 0.8 / kKmPerDeg;
    l.rm = s.rmwKm * (1.0 + 0.55 * std::min(z / 14.0, 1.0));
    l.stormDepth = 1.0 - std::pow(std::min(z / 16.5, 1.0), 1.6);  // winds fade upward
    l.inflow = std::exp(-z / 1.2);
    l.outflow = gauss((z - 13.5) / 2.0);
    l.deep = std::sin(geo::kPi * std::clamp(z / 16.0, 0.0, 1.0));
    l.bandLift = std::sin(geo::kPi * std::clamp(z / 10.0, 0.0, 1.0));
    l.cloudLayer = layer(z, 0.4, 11.0);
    l.bandCloudLayer = layer(z, 0.8, 8.0);
    l.iceLayer = layer(z, 8.0, 15.0);
    l.rainLayer = layer(z, -1.0, 5.5);
    l.snowLayer = layer(z, 5.0, 13.0);
    l.graupelLayer = layer(z, 4.5, 9.5);
    l.anvilZ = gauss((z - 13.0) / 1.6);
    l.warmCoreZ = gauss((z - 10.0) / 3.5);
    l.pressureDecay = std::exp(-z / 7.0);
    l.pressureAloftZ = gauss((z - 14.5) / 2.2);
    l.envT = z < 15.5 ? 28.5 - 6.5 * z : -72.25 - 2.4 * (z - 15.5);
    l.vapourZ = 0.0186 * std::exp(-z / 2.6);
    return l;
  }

  // Per level every term but the spiral bands' angle depends on radius alone, so a level is
  // generated from a table over r (0.5 km steps; linear interpolation is within ~5e-4 of the
  // narrowest 11 km Gaussian) plus the band angle per voxel: a value is a + b·band(θ, r) for
  // scalars, (ur, vt) for the horizontal wind.
  struct Radial {
    double a = 0.0, b = 0.0;  // scalar: a + b·band
    double logTerm = 0.0;     // ln(r/Rm)/tan(pitch), the bands' spiral phase
    double vt = 0.0, ur = 0.0;
  };
  static constexpr double kTableStepKm = 0.5;
  static constexpr double kBandCutoffKm = 650.0;  // bands fade out by 450…650 km

  static Radial radial(Var which, const Storm& s, const Level& l, double r) {
    Radial out;
    const double rm = l.rm;
    const double eyeX = r / (0.75 * rm);
    const double eye = 1.0 - gauss(eyeX * eyeX);  // 0 in the eye, 1 outside
    const double eyewall = gauss((r - rm) / 16.0);
    const double anvil = l.anvilZ * gauss(r / 430.0);
    static const double kInvTanPitch = 1.0 / std::tan(geo::radians(20.0));
    out.logTerm = std::log(r / rm) * kInvTanPitch;
    // Two logarithmic spiral bands from ~1.6 Rm out to ~500 km.
    const double envelope = smoothstep(1.3 * rm, 2.2 * rm, r) * std::exp(-r / 260.0) *
                            (1.0 - smoothstep(450.0, kBandCutoffKm, r));
    const double ring = gauss((r - s.rmwKm) / 15.0);
    const double a14 = std::pow(rm / r, 1.4);
    auto wind = [&] {
      // Holland profile, B = 1.4: v = Vmax · sqrt((Rm/r)^B · exp(1 − (Rm/r)^B)).
      const double holland = std::sqrt(a14 * std::exp(1.0 - a14));
      out.vt = s.vmax * holland * l.stormDepth - 9.0 * l.outflow * smoothstep(rm, 4.0 * rm, r);
      out.ur = -0.3 * out.vt * l.inflow + 14.0 * l.outflow * (r / (r + rm)) * std::exp(-r / 700.0);
      out.a = 15.0 * (s.vmax / 64.0) * gauss((r - rm) / 11.0) * l.deep - 1.4 * (1.0 - eye) * l.deep;
      out.b = 2.5 * envelope * l.bandLift;
    };
    switch (which) {
      case Var::QCLOUD:
      case Var::CLOUD:
        out.a = (0.0031 * eyewall * l.cloudLayer + 0.0004 * anvil) * eye;
        out.b = 0.0021 * l.bandCloudLayer * eye * envelope;
        if (which == Var::CLOUD) out.a += (0.0008 * anvil + 0.0005 * eyewall * l.iceLayer) * eye;
        break;
      case Var::QICE:
        out.a = (0.0008 * anvil + 0.0005 * eyewall * l.iceLayer) * eye;
        break;
      case Var::QRAIN:
        out.a = 0.0105 * ring * l.rainLayer * eye;
        out.b = 0.0062 * l.rainLayer * eye * envelope;
        break;
      case Var::QSNOW:
        out.a = (0.0012 * eyewall + 0.0004 * anvil) * l.snowLayer * eye;
        out.b = 0.0008 * l.snowLayer * eye * envelope;
        break;
      case Var::QGRAUP:
        out.a = 0.0150 * eyewall * l.graupelLayer * eye;
        break;
      case Var::PRECIP:
        out.a = (0.0105 * ring * l.rainLayer + (0.0012 * eyewall + 0.0004 * anvil) * l.snowLayer +
                 0.0150 * eyewall * l.graupelLayer) *
                eye;
        out.b = (0.0062 * l.rainLayer + 0.0008 * l.snowLayer) * eye * envelope;
        break;
      case Var::QVAPOR:
        out.a = l.vapourZ * (1.0 + 0.2 * gauss(r / 300.0)) * (0.85 + 0.15 * eye);
        break;
      case Var::TC:
        out.a = l.envT + 11.0 * (s.vmax / 64.0) * gauss(r / (1.2 * rm)) * l.warmCoreZ;
        break;
      case Var::P:
        out.a = -s.pressureDrop * (1.0 - std::exp(-a14)) * l.pressureDecay +
                2600.0 * (s.vmax / 64.0) * l.pressureAloftZ * gauss(r / (2.5 * rm));
        break;
      case Var::U:
      case Var::V:
      case Var::W:
      case Var::SPEED:
        wind();
        break;
    }
    return out;
  }

  static double cap(Var which) {
    switch (which) {
      case Var::QCLOUD:
        return 0.00332;
      case Var::CLOUD:
        return 0.00332;
      case Var::QICE:
        return 0.00099;
      case Var::QRAIN:
        return 0.01132;
      case Var::QSNOW:
        return 0.00135;
      case Var::QGRAUP:
        return 0.01638;
      case Var::PRECIP:
        return 0.01672;
      default:
        return std::numeric_limits<double>::infinity();
    }
  }

  // Level k of the grid into plane @p plane of @p f (k itself for a whole step).
  void generateLevel(Var which, const Storm& s, std::size_t step, std::size_t k, Field& f,
                     std::size_t plane) const {
    const double zM = vertical_.values[k];
    const Level l = level(s, zM);
    // The farthest any voxel can be from the centre: the domain's diagonal plus margin.
    const double spanKm =
        kKmPerDeg * std::hypot(kEastDeg - kWestDeg, kNorthDeg - kSouthDeg) + 500.0;
    std::vector<Radial> table(std::size_t(spanKm / kTableStepKm) + 2);
    for (std::size_t n = 0; n < table.size(); ++n)
      table[n] = radial(which, s, l, std::max(double(n) * kTableStepKm, 0.25));
    const bool banded = which != Var::QICE && which != Var::QGRAUP && which != Var::QVAPOR &&
                        which != Var::TC && which != Var::P && which != Var::U && which != Var::V;
    const bool windVector = which == Var::U || which == Var::V || which == Var::SPEED;
    const double limit = cap(which);
    const float* terrain = terrain_.data();
    for (std::size_t j = 0; j < f.ny; ++j) {
      const double latDeg = geo::degrees(lat_.values[j]);
      const double kmPerLonDeg = kKmPerDeg * std::cos(geo::radians(latDeg));
      const double dy = (latDeg - l.cLat) * kKmPerDeg;
      float* out = f.values.data() + f.nx * (j + f.ny * plane);
      for (std::size_t i = 0; i < f.nx; ++i) {
        if (zM < double(terrain[i + f.nx * j])) {
          out[i] = std::numeric_limits<float>::quiet_NaN();
          continue;
        }
        const double dx = (geo::degrees(lon_.values[i]) - l.cLon) * kmPerLonDeg;
        const double r = std::hypot(dx, dy);
        const double x = r / kTableStepKm;
        const std::size_t n = std::min(std::size_t(x), table.size() - 2);
        const double t = x - double(n);
        const Radial& p = table[n];
        const Radial& q = table[n + 1];
        const auto lerp = [t](double u, double v) { return u + t * (v - u); };
        double band = 0.0;
        if (banded && r < kBandCutoffKm) {
          const double phase =
              2.0 * (std::atan2(dy, dx) + lerp(p.logTerm, q.logTerm)) - s.bandPhase;
          const double c = 0.5 + 0.5 * std::cos(phase);
          band = c * c * c * c;
        }
        const double scalar = lerp(p.a, q.a) + lerp(p.b, q.b) * band;
        double value = std::min(scalar, limit);
        if (windVector) {
          const double rr = std::max(r, 0.25);
          const double c = dx / rr, sn = dy / rr, vt = lerp(p.vt, q.vt), ur = lerp(p.ur, q.ur);
          // Cyclonic (counter-clockwise) in the northern hemisphere, plus the steering flow.
          const double u = ur * c - vt * sn + s.envU * l.stormDepth;
          const double v = ur * sn + vt * c + s.envV * l.stormDepth;
          value = which == Var::U   ? u
                  : which == Var::V ? v
                                    : std::sqrt(u * u + v * v + scalar * scalar);
        }
        out[i] = float(value);
      }
    }
    if (detail_) addDetail(which, step, k, f, plane);
  }

  // Grid-scale structure on one generated level, in plane @p plane of @p f (docs/DATA.md). Hydrometeors: kept where the
  // noise is above 0, with an edge 0.1 of noise wide, and scaled by 1 + noise. W: updraft
  // cores where the noise is above 0.3, up to 4× the updraft there, within W's range.
  void addDetail(Var which, std::size_t step, std::size_t k, Field& f, std::size_t plane) const {
    const bool moisture = which == Var::QCLOUD || which == Var::CLOUD || which == Var::QICE ||
                          which == Var::QRAIN || which == Var::QSNOW || which == Var::QGRAUP ||
                          which == Var::PRECIP;
    if (!moisture && which != Var::W) return;
    std::vector<float> noise;
    detail_->level(step, k, noise);
    const double limit = moisture ? cap(which) : kVariables[std::size_t(Var::W)].max;
    float* out = f.values.data() + f.nx * f.ny * plane;
    for (std::size_t n = 0; n < noise.size(); ++n) {
      const double v = out[n], e = noise[n];
      if (!std::isfinite(v) || v == 0.0) continue;
      const double detailed = moisture ? v * smoothstep(-0.05, 0.05, e) * (1.0 + e)
                                       : v + std::max(v, 0.0) * 3.0 * smoothstep(0.25, 0.35, e);
      out[n] = float(std::min(detailed, limit));
    }
  }

  GridSize grid_;
  std::vector<float> terrain_;
  std::optional<DetailNoise> detail_;
};

}  // namespace

const std::vector<VariableInfo>& variables() { return kVariables; }

void fillAxes(const GridSize& grid, Axis& lon, Axis& lat, Axis& vertical) {
  auto linspace = [](Axis& a, const char* name, const char* units, std::size_t n, double v0,
                     double v1) {
    a.name = name;
    a.units = units;
    a.values.resize(n);
    for (std::size_t i = 0; i < n; ++i) a.values[i] = v0 + (v1 - v0) * double(i) / double(n - 1);
    a.classify();
  };
  linspace(lon, "longitude", "rad", grid.nx, geo::radians(kWestDeg), geo::radians(kEastDeg));
  linspace(lat, "latitude", "rad", grid.ny, geo::radians(kSouthDeg), geo::radians(kNorthDeg));
  linspace(vertical, "altitude", "m", grid.nz, kBottomMeters, kTopMeters);
}

std::unique_ptr<Dataset> openSynthetic(const GridSize& grid,
                                       std::optional<std::uint32_t> detailSeed) {
  return std::make_unique<SyntheticIsabel>(grid, detailSeed);
}

}  // namespace atmo::data::isabel
