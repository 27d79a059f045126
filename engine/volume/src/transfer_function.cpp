#include "atmoglobe/volume/transfer_function.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>

#include "atmoglobe/io/atomic_file.hpp"
#include "atmoglobe/io/srgb.hpp"
#include <nlohmann/json.hpp>

namespace atmo::volume {

namespace {

using ColorStop = TransferFunction::ColorStop;
using OpacityStop = TransferFunction::OpacityStop;

const std::vector<ColorStop>* namedColormap(const std::string& name) {
  static const std::vector<ColorStop> cloud = {{0.0, 0.55, 0.58, 0.62}, {1.0, 1.0, 1.0, 1.0}};
  // Blue – white – red, for perturbation fields centred on zero.
  static const std::vector<ColorStop> diverging = {
      {0.0, 0.23, 0.30, 0.75}, {0.5, 0.87, 0.87, 0.87}, {1.0, 0.71, 0.02, 0.15}};
  // Viridis at nine points of matplotlib's published table.
  static const std::vector<ColorStop> viridis = {
      {0.000, 0.267, 0.005, 0.329}, {0.125, 0.283, 0.141, 0.458}, {0.250, 0.254, 0.265, 0.530},
      {0.375, 0.207, 0.372, 0.553}, {0.500, 0.164, 0.471, 0.558}, {0.625, 0.128, 0.567, 0.551},
      {0.750, 0.135, 0.659, 0.518}, {0.875, 0.267, 0.749, 0.441}, {1.000, 0.993, 0.906, 0.144}};
  // Magma at nine points of matplotlib's published table.
  static const std::vector<ColorStop> magma = {
      {0.000, 0.001, 0.000, 0.014}, {0.125, 0.110, 0.066, 0.296}, {0.250, 0.316, 0.071, 0.485},
      {0.375, 0.512, 0.130, 0.508}, {0.500, 0.716, 0.215, 0.475}, {0.625, 0.907, 0.318, 0.392},
      {0.750, 0.987, 0.536, 0.382}, {0.875, 0.996, 0.765, 0.532}, {1.000, 0.987, 0.991, 0.750}};
  // Thermal: deep blue through cyan, yellow and red to near white, for temperatures.
  static const std::vector<ColorStop> thermal = {{0.00, 0.02, 0.02, 0.35}, {0.25, 0.10, 0.55, 0.85},
                                                 {0.50, 0.95, 0.90, 0.30}, {0.75, 0.90, 0.25, 0.10},
                                                 {1.00, 1.00, 0.95, 0.90}};
  if (name == "cloud") return &cloud;
  if (name == "diverging") return &diverging;
  if (name == "viridis") return &viridis;
  if (name == "magma") return &magma;
  if (name == "thermal") return &thermal;
  return nullptr;
}

std::vector<OpacityStop> defaultOpacity(const std::string& name) {
  // Opacity per voxel length: 0.1 means ~30 voxels of the top value are ~96 % opaque.
  if (name == "diverging") return {{0.0, 0.10}, {0.35, 0.0}, {0.65, 0.0}, {1.0, 0.10}};
  if (name == "cloud") return {{0.0, 0.0}, {0.04, 0.0}, {0.3, 0.04}, {1.0, 0.12}};
  return {{0.0, 0.0}, {0.1, 0.0}, {1.0, 0.08}};
}

template <typename Stop, typename Get>
double interpolate(const std::vector<Stop>& stops, double x, Get get) {
  if (x <= stops.front().x) return get(stops.front());
  for (std::size_t i = 1; i < stops.size(); ++i) {
    if (x <= stops[i].x) {
      const double t = (x - stops[i - 1].x) / std::max(stops[i].x - stops[i - 1].x, 1e-12);
      return get(stops[i - 1]) + t * (get(stops[i]) - get(stops[i - 1]));
    }
  }
  return get(stops.back());
}

}  // namespace

const std::vector<std::string>& TransferFunction::presetNames() {
  static const std::vector<std::string> names = {"cloud", "diverging", "viridis", "magma",
                                                  "thermal"};
  return names;
}

const std::vector<ColorStop>* TransferFunction::colormap(const std::string& name) {
  return namedColormap(name);
}

TransferFunction TransferFunction::fromStops(const std::vector<ColorStop>& colors,
                                             const std::vector<OpacityStop>& opacity,
                                             double minValue, double maxValue) {
  TransferFunction tf;
  tf.colors_ = colors;
  tf.opacity_ = opacity;
  tf.rebuild();
  tf.setRange(minValue, maxValue);
  return tf;
}

void TransferFunction::rebuild() {
  table_.resize(kEntries);
  for (int i = 0; i < kEntries; ++i) {
    const double x = double(i) / double(kEntries - 1);
    table_[std::size_t(i)] = glm::vec4(
        float(io::srgbDecode(interpolate(colors_, x, [](const ColorStop& s) { return s.r; }))),
        float(io::srgbDecode(interpolate(colors_, x, [](const ColorStop& s) { return s.g; }))),
        float(io::srgbDecode(interpolate(colors_, x, [](const ColorStop& s) { return s.b; }))),
        float(std::clamp(interpolate(opacity_, x, [](const OpacityStop& s) { return s.a; }), 0.0,
                         1.0)));
  }
}

void TransferFunction::setOpacity(const std::vector<OpacityStop>& opacity) {
  if (opacity.empty()) return;
  opacity_ = opacity;
  std::stable_sort(opacity_.begin(), opacity_.end(),
                   [](const OpacityStop& a, const OpacityStop& b) { return a.x < b.x; });
  for (auto& o : opacity_) {
    o.x = std::clamp(o.x, 0.0, 1.0);
    o.a = std::clamp(o.a, 0.0, 1.0);
  }
  rebuild();
}

bool TransferFunction::setColormap(const std::string& name) {
  const auto* c = namedColormap(name);
  if (c == nullptr) return false;
  colors_ = *c;
  colormapName_ = name;
  rebuild();
  return true;
}

std::string TransferFunction::toJson() const {
  nlohmann::json j;
  j["range"] = {min_, max_};
  if (!colormapName_.empty()) {
    j["colormap"] = colormapName_;
  } else {
    nlohmann::json stops = nlohmann::json::array();
    for (const auto& c : colors_) stops.push_back({c.x, c.r, c.g, c.b});
    j["colormap"] = stops;
  }
  nlohmann::json opacity = nlohmann::json::array();
  for (const auto& o : opacity_) opacity.push_back({o.x, o.a});
  j["opacity"] = opacity;
  return j.dump(2) + "\n";
}

Status TransferFunction::save(const std::string& path) const {
  return io::writeFileAtomic(path, toJson());
}

Result<TransferFunction> TransferFunction::preset(const std::string& name, double minValue,
                                                  double maxValue) {
  const auto* colors = colormap(name);
  if (colors == nullptr)
    return makeError(fmt::format("'{}': unknown preset; expected {} or a .json file", name,
                                 fmt::join(presetNames(), ", ")));
  TransferFunction tf = fromStops(*colors, defaultOpacity(name), minValue, maxValue);
  tf.colormapName_ = name;
  return tf;
}

Result<TransferFunction> TransferFunction::load(const std::string& path, double defaultMin,
                                                double defaultMax) {
  std::ifstream in(path);
  if (!in) return makeError(fmt::format("{}: cannot open transfer function file", path));
  std::ostringstream text;
  text << in.rdbuf();
  return parse(text.str(), defaultMin, defaultMax, path);
}

Result<TransferFunction> TransferFunction::parse(const std::string& text, double defaultMin,
                                                 double defaultMax, const std::string& path) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::exception& e) {
    return makeError(fmt::format("{}: not valid JSON: {}", path, e.what()));
  }
  auto fail = [&](const std::string& what) { return makeError(fmt::format("{}: {}", path, what)); };
  try {
    double lo = defaultMin, hi = defaultMax;
    if (j.contains("range")) {
      const auto& r = j.at("range");
      if (!r.is_array() || r.size() != 2) return fail("\"range\" must be [min, max]");
      lo = r[0].get<double>();
      hi = r[1].get<double>();
    }
    if (!(lo < hi) || !std::isfinite(lo) || !std::isfinite(hi))
      return fail("\"range\" must have min < max, both finite");
    std::vector<ColorStop> colors;
    std::string colormapName;
    const auto& cm = j.value("colormap", nlohmann::json("viridis"));
    if (cm.is_string()) {
      colormapName = cm.get<std::string>();
      const auto* named = namedColormap(cm.get<std::string>());
      if (named == nullptr) return fail("unknown colormap '" + cm.get<std::string>() + "'");
      colors = *named;
    } else {
      for (const auto& s : cm) {
        if (!s.is_array() || s.size() != 4) return fail("a colormap stop must be [x, r, g, b]");
        colors.push_back(
            {s[0].get<double>(), s[1].get<double>(), s[2].get<double>(), s[3].get<double>()});
      }
    }
    std::vector<OpacityStop> opacity;
    if (!j.contains("opacity")) return fail("missing \"opacity\": [[x, a], ...]");
    for (const auto& s : j.at("opacity")) {
      if (!s.is_array() || s.size() != 2) return fail("an opacity stop must be [x, a]");
      opacity.push_back({s[0].get<double>(), s[1].get<double>()});
    }
    if (colors.empty() || opacity.empty()) return fail("colormap and opacity need a stop each");
    for (std::size_t i = 1; i < colors.size(); ++i)
      if (colors[i].x < colors[i - 1].x) return fail("colormap stops must be sorted by x");
    for (std::size_t i = 1; i < opacity.size(); ++i)
      if (opacity[i].x < opacity[i - 1].x) return fail("opacity stops must be sorted by x");
    for (const auto& o : opacity)
      if (o.a < 0.0 || o.a > 1.0) return fail("opacity values must lie in 0..1");
    // x is the position across the range: 0 at its minimum, 1 at its maximum.
    for (const auto& o : opacity)
      if (!(o.x >= 0.0 && o.x <= 1.0)) return fail("opacity stops' x must lie in 0..1");
    for (const auto& c : colors)
      if (!(c.x >= 0.0 && c.x <= 1.0)) return fail("colormap stops' x must lie in 0..1");
    TransferFunction tf = fromStops(colors, opacity, lo, hi);
    tf.colormapName_ = colormapName;
    return tf;
  } catch (const nlohmann::json::exception& e) {
    return fail(std::string("unexpected content: ") + e.what());
  }
}

void TransferFunction::setRange(double minValue, double maxValue) {
  min_ = minValue;
  max_ = maxValue;
}

glm::dvec4 TransferFunction::evaluate(double value) const {
  const double x = (value - min_) / (max_ - min_);
  if (!(x >= 0.0 && x <= 1.0)) return glm::dvec4(0.0);
  // Same addressing as a linearly filtered 1D texture of kEntries texels over [0, 1].
  const double f = std::clamp(x * kEntries - 0.5, 0.0, double(kEntries - 1));
  const auto i = std::min(std::size_t(f), std::size_t(kEntries - 2));
  const double t = f - double(i);
  return glm::dvec4(table_[i]) * (1.0 - t) + glm::dvec4(table_[i + 1]) * t;
}

std::array<double, 2> TransferFunction::visibleRange() const {
  int first = -1, last = -1;
  for (int i = 0; i < kEntries; ++i) {
    if (table_[std::size_t(i)].w > 0.0f) {
      if (first < 0) first = i;
      last = i;
    }
  }
  if (first < 0) return {1.0, 0.0};  // nothing visible: an empty range
  // A texel's value reaches half a texel beyond its centre through linear filtering.
  const double step = (max_ - min_) / kEntries;
  return {min_ + (first - 0.5) * step, min_ + (last + 1.5) * step};
}

}  // namespace atmo::volume
