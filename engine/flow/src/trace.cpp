#include "atmoglobe/flow/trace.hpp"

#include <tbb/parallel_for.h>

#include <algorithm>
#include <array>
#include <cassert>
#include <cmath>
#include <glm/geometric.hpp>
#include <limits>

namespace atmo::flow {

double WindField::lastTime() const { return std::numeric_limits<double>::infinity(); }
double WindField::firstTime() const { return -std::numeric_limits<double>::infinity(); }

const char* describe(LineEnd end) {
  switch (end) {
    case LineEnd::Duration:
      return "duration";
    case LineEnd::LeftData:
      return "left the data";
    case LineEnd::MissingWind:
      return "missing wind";
    case LineEnd::DataTimeEnd:
      return "end of the data's time";
    case LineEnd::PointLimit:
      break;
  }
  return "point limit";
}

namespace {

using glm::dvec3;
using Status_ = WindSample::Status;

LineEnd endOf(Status_ s) { return s == Status_::Missing ? LineEnd::MissingWind : LineEnd::LeftData; }

// Dormand–Prince 5(4): the nodes, the stages' weights, the 5th-order solution (the 7th stage's
// row, so its last stage is the next step's first) and the 4th-order one it is compared with.
constexpr std::array<double, 7> kC{0.0, 1.0 / 5, 3.0 / 10, 4.0 / 5, 8.0 / 9, 1.0, 1.0};
constexpr double kA[7][6] = {
    {},
    {1.0 / 5},
    {3.0 / 40, 9.0 / 40},
    {44.0 / 45, -56.0 / 15, 32.0 / 9},
    {19372.0 / 6561, -25360.0 / 2187, 64448.0 / 6561, -212.0 / 729},
    {9017.0 / 3168, -355.0 / 33, 46732.0 / 5247, 49.0 / 176, -5103.0 / 18656},
    {35.0 / 384, 0.0, 500.0 / 1113, 125.0 / 192, -2187.0 / 6784, 11.0 / 84}};
constexpr std::array<double, 7> kB4{5179.0 / 57600, 0.0, 7571.0 / 16695, 393.0 / 640,
                                    -92097.0 / 339200, 187.0 / 2100, 1.0 / 40};

// One line being integrated: where and when it is, the step it will try next, and the wind at
// its point (Dormand–Prince's first stage, the last stage of the step before).
struct Walker {
  TraceLine line;
  dvec3 p{0.0};
  double t = 0.0;
  double h = 10.0;
  WindSample k1;
  bool hasK1 = false;
  bool done = false;
};

class Integrator {
 public:
  Integrator(const WindField& field, const TraceSettings& s, double start)
      : field_(field), s_(s), dir_(s.backward ? -1.0 : 1.0), start_(start) {}

  // Advances @p w to time @p tEnd (in the integration's direction) or to its end.
  void advance(Walker& w, double tEnd) const {
    while (!w.done && (tEnd - w.t) * dir_ > 1e-9) {
      if (!w.hasK1) {
        w.k1 = field_.at(w.p, w.t);
        if (w.k1.status != Status_::Value) return finish(w, endOf(w.k1.status));
        w.hasK1 = true;
      }
      const double remaining = std::abs(tEnd - w.t);
      const bool fixed = s_.fixedStepSeconds > 0.0;
      const double h = std::min(fixed ? s_.fixedStepSeconds : w.h, remaining);
      const Step step = fixed ? rk4(w, h) : dormandPrince(w, h);
      if (step.status != Status_::Value) {
        if (h > s_.minStepSeconds * (1.0 + 1e-9) && !fixed) {
          w.h = std::max(h * 0.25, s_.minStepSeconds);
          continue;
        }
        return finish(w, endOf(step.status));
      }
      if (!fixed && step.error > s_.toleranceMeters && h > s_.minStepSeconds * (1.0 + 1e-9)) {
        w.h = std::max(h * scale(step.error), s_.minStepSeconds);
        continue;
      }
      w.p = step.p;
      w.t += dir_ * h;
      w.k1 = step.k7;
      w.hasK1 = step.k7.status == Status_::Value;
      w.line.points.push_back({w.t - start_, w.p});
      // A step cut short to land on a span's end keeps the step it would have taken.
      if (!fixed && h >= w.h * (1.0 - 1e-9))
        w.h = std::min(h * scale(step.error), s_.maxStepSeconds);
      if (w.line.points.size() >= s_.maxPoints) return finish(w, LineEnd::PointLimit);
    }
  }

 private:
  struct Step {
    Status_ status = Status_::Value;
    dvec3 p{0.0};
    double error = 0.0;
    WindSample k7;  // the wind at p (Dormand–Prince's last stage)
  };

  static void finish(Walker& w, LineEnd end) {
    w.done = true;
    w.line.end = end;
  }

  // The factor the next step is scaled by for a step that made @p error (the usual controller:
  // 0.9 (tol/err)^(1/5), between 0.2 and 5).
  double scale(double error) const {
    if (!(error > 0.0)) return 5.0;
    return std::clamp(0.9 * std::pow(s_.toleranceMeters / error, 0.2), 0.2, 5.0);
  }

  Step dormandPrince(const Walker& w, double h) const {
    const double hs = dir_ * h;
    std::array<dvec3, 7> k;
    k[0] = w.k1.velocity;
    Step out;
    for (int i = 1; i < 7; ++i) {
      dvec3 y = w.p;
      for (int j = 0; j < i; ++j) y += hs * kA[i][j] * k[std::size_t(j)];
      const WindSample s = field_.at(y, w.t + kC[std::size_t(i)] * hs);
      if (s.status != Status_::Value) return {s.status, {}, 0.0, {}};
      k[std::size_t(i)] = s.velocity;
      if (i == 6) {
        out.p = y;
        out.k7 = s;
      }
    }
    dvec3 y4 = w.p;
    for (std::size_t i = 0; i < 7; ++i) y4 += hs * kB4[i] * k[i];
    out.error = glm::length(out.p - y4);
    return out;
  }

  Step rk4(const Walker& w, double h) const {
    const double hs = dir_ * h;
    const dvec3 k1 = w.k1.velocity;
    std::array<WindSample, 3> s;
    s[0] = field_.at(w.p + 0.5 * hs * k1, w.t + 0.5 * hs);
    if (s[0].status != Status_::Value) return {s[0].status, {}, 0.0, {}};
    s[1] = field_.at(w.p + 0.5 * hs * s[0].velocity, w.t + 0.5 * hs);
    if (s[1].status != Status_::Value) return {s[1].status, {}, 0.0, {}};
    s[2] = field_.at(w.p + hs * s[1].velocity, w.t + hs);
    if (s[2].status != Status_::Value) return {s[2].status, {}, 0.0, {}};
    Step out;
    out.p = w.p + hs / 6.0 * (k1 + 2.0 * s[0].velocity + 2.0 * s[1].velocity + s[2].velocity);
    out.k7 = field_.at(out.p, w.t + hs);
    if (out.k7.status != Status_::Value) return {out.k7.status, {}, 0.0, {}};
    return out;
  }

  const WindField& field_;
  const TraceSettings& s_;
  double dir_, start_;
};

// The times the lines stop at on their way to @p end: the field's breaks, and about 20 even
// pieces of the duration between them (for progress; whole steps of a fixed step @p fixed, so
// that they cut none), in the integration's direction.
std::vector<double> stops(const WindField& field, double start, double end, double fixed) {
  const double lo = std::min(start, end), hi = std::max(start, end);
  std::vector<double> t = field.breaks(lo, hi);
  const double piece = fixed > 0.0 ? fixed * std::ceil((hi - lo) / 20.0 / fixed) : (hi - lo) / 20.0;
  const double dir = end < start ? -1.0 : 1.0;
  for (int i = 1; i < 20 && piece * i < hi - lo; ++i) t.push_back(start + dir * piece * i);
  t.push_back(end);
  std::sort(t.begin(), t.end());
  t.erase(std::unique(t.begin(), t.end()), t.end());
  if (end < start) std::reverse(t.begin(), t.end());
  return t;
}

}  // namespace

Result<std::vector<TraceLine>> trace(WindField& field, const std::vector<glm::dvec3>& seeds,
                                     double startSeconds, const TraceSettings& settings,
                                     const std::function<void(double, double)>& progress) {
  assert(settings.durationSeconds > 0.0 && settings.toleranceMeters > 0.0);
  const double dir = settings.backward ? -1.0 : 1.0;
  double end = startSeconds + dir * settings.durationSeconds;
  LineEnd timeEnd = LineEnd::Duration;
  const double limit = settings.backward ? field.firstTime() : field.lastTime();
  if ((end - limit) * dir > 0.0) {
    end = std::clamp(limit, std::min(startSeconds, end), std::max(startSeconds, end));
    timeEnd = LineEnd::DataTimeEnd;
  }
  std::vector<Walker> walkers(seeds.size());
  for (std::size_t i = 0; i < seeds.size(); ++i) {
    walkers[i].p = seeds[i];
    walkers[i].t = startSeconds;
    walkers[i].h = std::min(10.0, settings.maxStepSeconds);
    walkers[i].line.points.push_back({0.0, seeds[i]});
  }
  const Integrator integrator(field, settings, startSeconds);
  double from = startSeconds;
  for (double to : stops(field, startSeconds, end, settings.fixedStepSeconds)) {
    if (auto s = field.prepare(std::min(from, to), std::max(from, to)); !s) return s.error();
    tbb::parallel_for(std::size_t(0), walkers.size(),
                      [&](std::size_t i) { integrator.advance(walkers[i], to); });
    from = to;
    if (progress) progress(std::abs(to - startSeconds), std::abs(end - startSeconds));
  }
  std::vector<TraceLine> lines;
  lines.reserve(walkers.size());
  for (Walker& w : walkers) {
    if (!w.done) w.line.end = timeEnd;
    lines.push_back(std::move(w.line));
  }
  return lines;
}

}  // namespace atmo::flow
