#include "atmoglobe/volume/isosurface.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/io/srgb.hpp"

namespace atmo::volume {

namespace {

struct NamedColor {
  const char* name;
  int rgb;  // sRGB, 0xRRGGBB
};

// Picked to read against the dark globe and the cloud transfer function's greys.
constexpr NamedColor kNamed[] = {
    {"white", 0xf2f2f2}, {"grey", 0x9a9a9a},  {"red", 0xd7301f},   {"orange", 0xf28e2b},
    {"yellow", 0xf1d54a}, {"green", 0x59a14f}, {"cyan", 0x4fc3d9},  {"blue", 0x3a6fd8},
    {"magenta", 0xc44fd0}};
// The palette a surface without a colour takes, in order.
constexpr int kPalette[kMaxIsoSurfaces] = {0xf2f2f2, 0xf28e2b, 0x4fc3d9, 0xc44fd0};

glm::dvec3 linearOf(int rgb) {
  return {io::srgbDecode(double((rgb >> 16) & 0xff) / 255.0),
          io::srgbDecode(double((rgb >> 8) & 0xff) / 255.0),
          io::srgbDecode(double(rgb & 0xff) / 255.0)};
}

Result<glm::dvec3> parseColor(const std::string& part, const std::string& text) {
  for (const auto& c : kNamed)
    if (part == c.name) return linearOf(c.rgb);
  if (part.size() == 7 && part[0] == '#' &&
      std::all_of(part.begin() + 1, part.end(), [](char c) { return std::isxdigit(c) != 0; }))
    return linearOf(int(std::stol(part.substr(1), nullptr, 16)));
  return makeUsageError(fmt::format("--iso '{}': colour '{}': expected #RRGGBB or one of {}",
                                    text, part, fmt::join(isoColorNames(), ", ")));
}

}  // namespace

const std::vector<std::string>& isoColorNames() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& c : kNamed) n.push_back(c.name);
    return n;
  }();
  return names;
}

glm::dvec3 isoPaletteColor(int index) {
  return linearOf(kPalette[std::clamp(index, 0, kMaxIsoSurfaces - 1)]);
}

Result<std::vector<IsoSurface>> parseIsoList(const std::string& text) {
  const std::string expected = fmt::format(
      "expected up to {} surfaces V[:COLOR[:OPACITY]] separated by commas", kMaxIsoSurfaces);
  if (text.empty()) return makeUsageError(fmt::format("--iso '': {}", expected));
  std::vector<IsoSurface> out;
  for (const std::string& item : splitList(text, ',')) {
    const std::vector<std::string> parts = splitList(item, ':');
    if (parts.size() > 3 || parts[0].empty())
      return makeUsageError(fmt::format("--iso '{}': '{}': {}", text, item, expected));
    IsoSurface s;
    const auto value = parseNumber(parts[0]);
    if (!value)
      return makeUsageError(
          fmt::format("--iso '{}': '{}' is not a number: expected a value of the variable", text,
                      parts[0]));
    s.value = *value;
    s.colorLinear = isoPaletteColor(int(out.size()));
    if (parts.size() >= 2 && !parts[1].empty()) {
      auto color = parseColor(parts[1], text);
      if (!color) return color.error();
      s.colorLinear = color.value();
    }
    if (parts.size() == 3) {
      const auto opacity = parseNumber(parts[2]);
      if (!opacity || !(*opacity > 0.0 && *opacity <= 1.0))
        return makeUsageError(
            fmt::format("--iso '{}': opacity '{}': expected a number in (0, 1]", text, parts[2]));
      s.opacity = *opacity;
    }
    for (const IsoSurface& o : out)
      if (o.value == s.value)
        return makeUsageError(
            fmt::format("--iso '{}': the value {} is given twice: expected distinct values", text,
                        parts[0]));
    out.push_back(s);
    if (int(out.size()) > kMaxIsoSurfaces)
      return makeUsageError(fmt::format("--iso '{}': {}", text, expected));
  }
  return out;
}

std::string isoListText(const std::vector<IsoSurface>& surfaces) {
  std::vector<std::string> items;
  for (const IsoSurface& s : surfaces) {
    int rgb[3];
    for (int c = 0; c < 3; ++c) rgb[c] = int(std::lround(io::srgbEncode(s.colorLinear[c]) * 255.0));
    items.push_back(fmt::format("{}:#{:02x}{:02x}{:02x}:{}", s.value, rgb[0], rgb[1], rgb[2],
                                s.opacity));
  }
  return fmt::format("{}", fmt::join(items, ","));
}

}  // namespace atmo::volume
