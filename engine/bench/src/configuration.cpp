#include "atmoglobe/bench/configuration.hpp"

#include <fmt/format.h>

#include <cmath>

#include "atmoglobe/volume/ray_cast_settings.hpp"

namespace atmo::bench {

namespace {

// The adaptive method's switches, in label order: label part, method-column suffix, the member,
// and its default (a part is written, and parsed, where the member differs from it).
struct Switch {
  const char* label;
  const char* column;
  bool Configuration::*member;
  bool byDefault;
};
constexpr Switch kSwitches[] = {
    {"no-skip", "-noskip", &Configuration::skipping, true},
    {"no-preint", "-nopreint", &Configuration::preintegrated, true},
    {"whole-mesh", "-wholemesh", &Configuration::visibleBounds, true},
    {"no-early-stop", "-noearlystop", &Configuration::earlyStop, true},
    {"half", "-half", &Configuration::half, false},
    {"no-faces", "-nofaces", &Configuration::faceStops, true},
};

}  // namespace

std::string Configuration::label() const {
  if (moving) return "moving";
  if (cartesian) return fmt::format("cartesian/{}", setting);
  if (method == volume::Method::Paper) return fmt::format("paper/{}", int(setting));
  std::string out = fmt::format("adaptive/{}", setting);
  if (format != volume::TextureFormat::R32F) out += std::string("/") + volume::toString(format);
  for (const Switch& s : kSwitches)
    if (this->*s.member != s.byDefault) out += std::string("/") + s.label;
  if (iso) out += isoOnly ? "/iso-only" : "/iso";
  if (reduction > 1) out += fmt::format("/r{}", reduction);
  return out;
}

std::string Configuration::methodColumn() const {
  if (moving) return "moving";
  if (cartesian) return "cartesian";
  if (method == volume::Method::Paper) return "paper";
  std::string out = "adaptive";
  for (const Switch& s : kSwitches)
    if (this->*s.member != s.byDefault) out += s.column;
  if (iso) out += isoOnly ? "-isoonly" : "-iso";
  if (reduction > 1) out += "-reduced";
  return out;
}

volume::RayCastSettings Configuration::rayCast(const std::vector<volume::IsoSurface>& surfaces) const {
  volume::RayCastSettings r;
  if (iso) {
    r.iso.surfaces = surfaces;
    r.iso.showVolume = !isoOnly;
  }
  r.method = method;
  r.samples = int(setting);
  r.stepVoxels = cartesian ? 0.5 : setting;  // Cartesian: half the smallest voxel side
  r.emptySpaceSkipping = skipping;
  r.preintegrated = preintegrated;
  r.visibleBounds = visibleBounds;
  r.earlyTermination = method == volume::Method::Adaptive && earlyStop;
  r.faceStops = faceStops;
  return r;
}

Result<Configuration> parseConfiguration(const std::string& label) {
  if (label == "moving") {
    Configuration c;
    c.moving = true;
    c.reduction = volume::MovingQuality{}.reduction;
    return c;
  }
  const std::vector<std::string> parts = splitList(label, '/');
  const auto bad = [&](const std::string& why) {
    return makeError(fmt::format("configuration '{}': {} (expected paper/N, "
                                 "adaptive/STEP[/r16f|/r8][/no-skip][/no-preint][/whole-mesh]"
                                 "[/no-early-stop][/half][/no-faces][/iso|/iso-only][/rN], cartesian/SCALE or moving)",
                                 label, why));
  };
  if (parts.size() < 2) return bad("no setting");
  const auto setting = parseNumber(parts[1]);
  if (!setting) return bad("setting '" + parts[1] + "' is not a number");
  Configuration c;
  c.setting = *setting;
  if (parts[0] == "paper") {
    if (parts.size() != 2 || !(c.setting >= volume::kSampleLimits.min) ||
        !(c.setting <= volume::kSampleLimits.max) || c.setting != std::floor(c.setting))
      return bad(fmt::format("paper takes a whole number of samples, {}..{}",
                             volume::kSampleLimits.min, volume::kSampleLimits.max));
    c.method = volume::Method::Paper;
    c.skipping = false;
    return c;
  }
  if (parts[0] == "cartesian") {
    if (parts.size() != 2 || !kCartesianScaleLimits.contains(c.setting))
      return bad(fmt::format("cartesian takes a voxel scale, {}..{}", kCartesianScaleLimits.min,
                             kCartesianScaleLimits.max));
    c.cartesian = true;
    c.skipping = false;
    return c;
  }
  if (parts[0] != "adaptive") return bad("unknown method '" + parts[0] + "'");
  if (!volume::kStepVoxelLimits.contains(c.setting))
    return bad(fmt::format("adaptive takes a step of {}..{} voxels", volume::kStepVoxelLimits.min,
                           volume::kStepVoxelLimits.max));
  for (std::size_t i = 2; i < parts.size(); ++i) {
    bool known = false;
    for (const Switch& s : kSwitches)
      if (parts[i] == s.label) {
        c.*s.member = !s.byDefault;
        known = true;
      }
    if (known) continue;
    if ((parts[i] == "iso" || parts[i] == "iso-only") && !c.iso) {
      c.iso = true;
      c.isoOnly = parts[i] == "iso-only";
      continue;
    }
    if (parts[i].size() >= 2 && parts[i][0] == 'r' && parts[i] != "r8" && parts[i] != "r16f" &&
        parts[i] != "r32f") {
      const auto r = parseNumber(parts[i].substr(1));
      if (!r || *r != std::floor(*r) || *r < 2 || *r > volume::kReductionLimits.max)
        return bad(fmt::format("reduction '{}' is not r2..r{}", parts[i], volume::kReductionLimits.max));
      c.reduction = int(*r);
      continue;
    }
    auto f = volume::parseTextureFormat(parts[i]);
    if (!f) return bad("unknown option '" + parts[i] + "'");
    c.format = f.value();
  }
  return c;
}

std::vector<std::string> protocolLabels(bool quick) {
  // Quick: paper/128, the default and the Cartesian baseline.
  if (quick) return {"paper/128", "adaptive/0.5", "cartesian/1"};
  return {"paper/64",      "paper/128",         "adaptive/0.5",          "cartesian/1",
          "paper/256",     "adaptive/0.25",     "adaptive/1",            "adaptive/0.5/no-skip",
          "adaptive/0.5/no-preint",             "adaptive/0.5/r16f",     "adaptive/0.5/r8",
          "adaptive/0.5/half"};
}

}  // namespace atmo::bench
