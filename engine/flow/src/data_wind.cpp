#include "atmoglobe/flow/data_wind.hpp"

#include <fmt/format.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cassert>
#include <cctype>
#include <cmath>
#include <limits>
#include <numeric>
#include <optional>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/volume/volume_source.hpp"

namespace atmo::flow {

using glm::dvec3;
using reference::ProbeValue;

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const data::Variable* byStandardName(const data::Dataset& d, const std::string& name) {
  for (const data::Variable& v : d.variables())
    if (v.standardName == name && d.variable(v.name)) return &v;
  return nullptr;
}

const data::Variable* byName(const data::Dataset& d, const std::string& name) {
  auto v = d.variable(name);
  return v ? v.value() : nullptr;
}

// Metres per second, however the file spells it ("m s-1", "m/s", "m s**-1", "meters/second").
bool metresPerSecond(const std::string& units) {
  std::string u;
  for (char c : units)
    if (!std::isspace(static_cast<unsigned char>(c))) u += char(std::tolower(static_cast<unsigned char>(c)));
  for (const char* ok : {"ms-1", "m/s", "ms**-1", "ms^-1", "m.s-1", "m*s-1", "meters/second",
                         "metres/second", "meter/second", "metre/second", "meterspersecond"})
    if (u == ok) return true;
  return false;
}

// The grid's axes are not east and north: a lattice's or a rotated pole's, unless the file
// says by standard name that its wind is the Earth's.
bool gridRelativeWind(const data::Dataset& d, const data::Variable& u) {
  if (u.standardName == "eastward_wind") return false;
  if (u.standardName == "grid_eastward_wind" || u.standardName == "x_wind") return true;
  return d.lattice().has_value() || !d.gridRotation().isIdentity();
}

Status checkUnits(const data::Variable& v, const std::string& option) {
  if (v.units.empty() || metresPerSecond(v.units)) return Ok{};
  return makeUsageError(
      fmt::format("{}: {} is in '{}', expected a wind in m s-1", option, v.name, v.units));
}

// The data's own wind where the user named none: by standard name, then by name.
std::optional<std::array<const data::Variable*, 3>> foundWind(const data::Dataset& d) {
  const std::pair<const char*, const char*> standard[] = {
      {"eastward_wind", "northward_wind"}, {"grid_eastward_wind", "grid_northward_wind"},
      {"x_wind", "y_wind"}};
  for (auto [u, v] : standard)
    if (const data::Variable *a = byStandardName(d, u), *b = byStandardName(d, v); a && b)
      return std::array{a, b, byStandardName(d, "upward_air_velocity")};
  const std::array<const char*, 3> names[] = {{"U", "V", "W"}, {"ua", "va", "wa"}, {"u", "v", "w"}};
  for (const auto& n : names)
    if (const data::Variable *a = byName(d, n[0]), *b = byName(d, n[1]); a && b)
      return std::array{a, b, byName(d, n[2])};
  return std::nullopt;
}

}  // namespace

namespace {

// An upward wind (W, wa or w) the file has but the dataset refuses (another grid: not among
// its variables, so not found by standard name either): why, in the dataset's words; empty
// where there is none.
std::string upwardLeftOut(const data::Dataset& d) {
  for (const char* name : {"W", "wa", "w"})
    if (auto v = d.variable(name); !v && v.error().message.find(": no variable '") == std::string::npos)
      return v.error().message;
  return {};
}

}  // namespace

Result<WindVariables> findWind(const data::Dataset& d, const std::string& given,
                               const std::string& option) {
  std::array<const data::Variable*, 3> vars{};
  if (given.empty()) {
    const auto found = foundWind(d);
    if (!found)
      return makeUsageError(fmt::format(
          "{}: no wind found (by standard name eastward_wind/northward_wind or as U,V / ua,va / "
          "u,v); name its variables with {} U,V[,W]",
          d.source(), option));
    vars = *found;
  } else {
    const std::vector<std::string> names = splitList(given, ',');
    if (names.size() < 2 || names.size() > 3)
      return makeUsageError(
          fmt::format("{} '{}': expected U,V or U,V,W (the variables' names)", option, given));
    for (std::size_t i = 0; i < names.size(); ++i) {
      auto v = d.variable(names[i]);
      if (!v) return makeUsageError(option + ": " + v.error().message);
      vars[i] = v.value();
    }
  }
  for (const data::Variable* v : vars)
    if (v)
      if (auto s = checkUnits(*v, option); !s) return s.error();
  return WindVariables{vars[0]->name, vars[1]->name, vars[2] ? vars[2]->name : std::string(),
                       gridRelativeWind(d, *vars[0]),
                       given.empty() && !vars[2] ? upwardLeftOut(d) : std::string()};
}

Status checkSeeds(WindField& wind, const std::vector<geo::Cartographic>& seeds, double t,
                  const data::Dataset& d) {
  if (auto s = wind.prepare(t, t); !s) return s;
  for (std::size_t i = 0; i < seeds.size(); ++i)
    if (wind.at(geo::toCartesian(seeds[i]), t).status == WindSample::Status::Outside) {
      const auto [lo, hi] = d.levelBounds();
      return makeUsageError(fmt::format(
          "seed {} ({:.4f},{:.4f},{:.0f} m) lies outside the data of {} (its grid, heights "
          "{:.0f}..{:.0f} m)",
          i + 1, geo::degrees(seeds[i].longitudeRadians), geo::degrees(seeds[i].latitudeRadians),
          seeds[i].heightMeters, d.source(), lo, hi));
    }
  return Ok{};
}

namespace {

// The fractional step of the time axis @p time at @p seconds (clamped to the axis).
double stepOfSeconds(const data::Axis& time, double seconds) {
  const auto& t = time.values;
  if (t.size() < 2) return 0.0;
  if (seconds <= t.front()) return 0.0;
  if (seconds >= t.back()) return double(t.size() - 1);
  const auto hi = std::upper_bound(t.begin(), t.end(), seconds);
  const auto i = std::size_t(hi - t.begin()) - 1;
  return double(i) + (seconds - t[i]) / (t[i + 1] - t[i]);
}

}  // namespace

double timeOfStep(const data::Dataset& d, double step) {
  const auto& t = d.time().values;
  if (t.empty()) return 0.0;
  const double s = std::clamp(step, 0.0, double(t.size() - 1));
  const auto i = std::min(std::size_t(s), t.size() - 1);
  if (i + 1 >= t.size()) return t[i];
  return t[i] + (s - double(i)) * (t[i + 1] - t[i]);
}

struct StepSamples::Step {
  std::vector<std::unique_ptr<reference::Probe>> probes;
};

StepSamples::StepSamples(std::shared_ptr<const data::Dataset> dataset,
                         std::vector<std::string> variables)
    : dataset_(std::move(dataset)), variables_(std::move(variables)) {}
StepSamples::~StepSamples() = default;

Status StepSamples::prepare(double t0, double t1) {
  const double s0 = stepOfSeconds(dataset_->time(), t0), s1 = stepOfSeconds(dataset_->time(), t1);
  const auto first = std::size_t(std::floor(s0)), last = std::size_t(std::ceil(s1));
  std::erase_if(steps_, [&](const auto& e) { return e.first < first || e.first > last; });
  for (std::size_t i = first; i <= last; ++i) {
    if (steps_.count(i)) continue;
    auto step = std::make_unique<Step>();
    for (const std::string& name : variables_) {
      volume::VolumeRequest request;
      request.variable = name;
      request.time = double(i);
      request.closePoles = false;  // a ring mean of a wind component is no wind
      auto loaded = volume::loadVolume(dataset_, request);
      if (!loaded) return loaded.error();
      step->probes.push_back(std::make_unique<reference::Probe>(reference::sceneOf(loaded.value())));
    }
    steps_.emplace(i, std::move(step));
  }
  return Ok{};
}

ProbeValue StepSamples::at(std::size_t index, const geo::Cartographic& c, double t) const {
  const double s = stepOfSeconds(dataset_->time(), t);
  const auto i = std::size_t(std::floor(s));
  const double f = s - double(i);
  const auto one = [&](std::size_t step) {
    const auto it = steps_.find(step);
    assert(it != steps_.end() && "StepSamples::at outside the prepared times");
    if (it == steps_.end()) return ProbeValue{};
    return it->second->probes[index]->at(c.longitudeRadians, c.latitudeRadians, c.heightMeters);
  };
  const ProbeValue a = one(i);
  if (f < 1e-12 || a.status != ProbeValue::Status::Value) return a;
  const ProbeValue b = one(i + 1);
  if (b.status != ProbeValue::Status::Value) return b;
  return {ProbeValue::Status::Value, a.value + f * (b.value - a.value)};
}

namespace {
std::vector<std::string> windNames(const WindVariables& w) {
  std::vector<std::string> n{w.u, w.v};
  if (!w.w.empty()) n.push_back(w.w);
  return n;
}
}  // namespace

DataWind::DataWind(std::shared_ptr<const data::Dataset> dataset, WindVariables wind)
    : wind_(std::move(wind)), samples_(std::move(dataset), windNames(wind_)) {}

dvec3 DataWind::toEarth(const geo::Cartographic& c, double u, double v) const {
  const data::Dataset& d = samples_.dataset();
  const geo::LocalFrame f = geo::localFrame(c.longitudeRadians, c.latitudeRadians);
  if (!wind_.gridRelative) return u * f.east + v * f.north;
  if (const auto lattice = d.lattice()) {
    const glm::dvec2 x = lattice->xDirection(c.longitudeRadians);
    const glm::dvec2 y = lattice->yDirection(c.longitudeRadians);
    return u * (x.x * f.east + x.y * f.north) + v * (y.x * f.east + y.y * f.north);
  }
  const geo::GridRotation& turn = d.gridRotation();
  const geo::Cartographic g = turn.gridOf(c);
  const geo::LocalFrame gf = geo::localFrame(g.longitudeRadians, g.latitudeRadians);
  return u * turn.earthOf(gf.east) + v * turn.earthOf(gf.north);
}

WindSample DataWind::at(const dvec3& p, double t) const {
  const geo::Cartographic c = geo::toCartographic(p);
  double uvw[3] = {0.0, 0.0, 0.0};
  const std::size_t n = wind_.w.empty() ? 2 : 3;
  for (std::size_t i = 0; i < n; ++i) {
    const ProbeValue v = samples_.at(i, c, t);
    if (v.status == ProbeValue::Status::Outside) return {};
    if (v.status == ProbeValue::Status::Missing || !std::isfinite(v.value))
      return {WindSample::Status::Missing, {}};
    uvw[i] = v.value;
  }
  const dvec3 up = geo::surfaceNormal(c.longitudeRadians, c.latitudeRadians);
  return {WindSample::Status::Value, toEarth(c, uvw[0], uvw[1]) + uvw[2] * up};
}

std::vector<double> DataWind::breaks(double t0, double t1) const {
  std::vector<double> out;
  for (double t : samples_.dataset().time().values)
    if (t > t0 && t < t1) out.push_back(t);
  return out;
}

double DataWind::lastTime() const {
  const auto& t = samples_.dataset().time().values;
  return t.empty() ? 0.0 : t.back();
}
double DataWind::firstTime() const {
  const auto& t = samples_.dataset().time().values;
  return t.empty() ? 0.0 : t.front();
}

Result<SampledLines> sampleAlong(std::shared_ptr<const data::Dataset> dataset,
                                 std::vector<TraceLine> lines,
                                 const std::vector<std::string>& variables, double start,
                                 bool frozen) {
  SampledLines out;
  out.variables = variables;
  for (const std::string& name : variables) {
    auto v = dataset->variable(name);
    if (!v) return makeUsageError("--sample: " + v.error().message);
    out.units.push_back(v.value()->units);
  }
  // Every point by its data time, so that the steps are read in order, two at a time.
  struct Ref {
    std::size_t row;
    const TracePoint* point;
    double t;
  };
  std::vector<Ref> refs;
  for (const TraceLine& l : lines)
    for (const TracePoint& p : l.points)
      refs.push_back({refs.size(), &p, frozen ? start : start + p.timeSeconds});
  out.values.assign(variables.size(), std::vector<double>(refs.size(), kNaN));
  std::stable_sort(refs.begin(), refs.end(), [](const Ref& a, const Ref& b) { return a.t < b.t; });
  StepSamples samples(dataset, variables);
  const data::Axis& time = dataset->time();
  for (std::size_t a = 0; a < refs.size() && !variables.empty();) {
    // The points within one step's span: from refs[a] to the next step's time.
    const double step = std::floor(stepOfSeconds(time, refs[a].t));
    const double spanEnd = timeOfStep(*dataset, step + 1.0);
    std::size_t b = a;
    while (b < refs.size() && (refs[b].t <= spanEnd || b == a)) ++b;
    if (auto s = samples.prepare(refs[a].t, refs[b - 1].t); !s) return s.error();
    tbb::parallel_for(a, b, [&](std::size_t i) {
      const geo::Cartographic c = geo::toCartographic(refs[i].point->positionMeters);
      for (std::size_t v = 0; v < variables.size(); ++v) {
        const ProbeValue pv = samples.at(v, c, refs[i].t);
        if (pv.status == ProbeValue::Status::Value) out.values[v][refs[i].row] = pv.value;
      }
    });
    a = b;
  }
  out.lines = std::move(lines);
  return out;
}

data::TrajectoryTable tableOf(const SampledLines& s) {
  data::TrajectoryTable t;
  for (const TraceLine& l : s.lines) {
    t.rowSize.push_back(l.points.size());
    t.ends.push_back(describe(l.end));
    for (const TracePoint& p : l.points) {
      const geo::Cartographic c = geo::toCartographic(p.positionMeters);
      t.timeSeconds.push_back(p.timeSeconds);
      t.longitudeDeg.push_back(geo::degrees(c.longitudeRadians));
      t.latitudeDeg.push_back(geo::degrees(c.latitudeRadians));
      t.altitudeMeters.push_back(c.heightMeters);
    }
  }
  for (std::size_t v = 0; v < s.variables.size(); ++v)
    t.columns.push_back({s.variables[v], s.units[v], s.values[v]});
  return t;
}

}  // namespace atmo::flow
