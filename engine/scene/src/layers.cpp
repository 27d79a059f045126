#include "atmoglobe/scene/layers.hpp"

#include <fmt/format.h>
#include <array>
#include <utility>

namespace atmo::scene {

namespace {
const std::array<std::pair<const char*, Layer>, 11> kLayers = {{
    {"globe", Layer::Globe},
    {"terrain", Layer::Terrain},
    {"imagery", Layer::Imagery},
    {"rivers", Layer::Rivers},
    {"coastlines", Layer::Coastlines},
    {"borders", Layer::Borders},
    {"graticule", Layer::Graticule},
    {"track", Layer::Track},
    {"volume", Layer::Volume},
    {"marker", Layer::Marker},
    {"path", Layer::Path},
}};
}  // namespace

const std::vector<std::string>& Layers::names() {
  static const std::vector<std::string> n = [] {
    std::vector<std::string> v;
    for (const auto& [name, layer] : kLayers) v.emplace_back(name);
    return v;
  }();
  return n;
}

Layers Layers::all() {
  Layers l;
  for (const auto& [name, layer] : kLayers) l.set(layer, true);
  return l;
}

Layers Layers::defaults() {
  Layers l = all();
  l.set(Layer::Marker, false);
  l.set(Layer::Path, false);  // a recording does not show its own path
  l.set(Layer::Rivers, false);  // asked for: they crowd a picture of the data
  return l;
}

Result<Layers> Layers::parse(std::string_view list) {
  Layers out;
  std::size_t start = 0;
  while (start <= list.size()) {
    const std::size_t comma = std::min(list.find(',', start), list.size());
    const std::string_view item = list.substr(start, comma - start);
    bool found = false;
    for (const auto& [name, layer] : kLayers) {
      if (item == name) {
        if (out.has(layer)) return makeError(fmt::format("--layers: '{}' is listed twice", item));
        out.set(layer, true);
        found = true;
      }
    }
    if (!found)
      return makeError(
          fmt::format("--layers: unknown layer '{}', expected a comma-separated list "
                      "of {}",
                      item, fmt::join(names(), ", ")));
    start = comma + 1;
  }
  return out;
}

Layer Layers::only() const {
  for (const auto& [name, layer] : kLayers)
    if (has(layer)) return layer;
  return Layer::Globe;
}

std::string Layers::toString() const {
  std::string s;
  for (const auto& [name, layer] : kLayers)
    if (has(layer)) s += (s.empty() ? "" : ",") + std::string(name);
  return s;
}

}  // namespace atmo::scene
