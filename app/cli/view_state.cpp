#include "cli/view_state.hpp"

#include "cli/report.hpp"

#include <fmt/format.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/io/atomic_file.hpp"

namespace atmo::app {

using nlohmann::json;

Status saveState(const std::string& path, const ViewState& s) {
  json j;
  j["format"] = "atmoglobe view state";
  j["version"] = 1;
  j["data"] = s.data;
  if (!s.grid.empty()) j["grid"] = s.grid;
  j["variable"] = s.variable;
  j["time"] = s.time;
  j["camera"] = {{"lon_deg", geo::degrees(s.camera.longitudeRadians)},
                 {"lat_deg", geo::degrees(s.camera.latitudeRadians)},
                 {"range_km", s.camera.rangeMeters / 1000.0},
                 {"heading_deg", geo::degrees(s.camera.headingRadians)},
                 {"pitch_deg", geo::degrees(s.camera.pitchRadians)}};
  j["vscale"] = s.exaggeration;
  j["layers"] = s.layers;
  if (!s.transferJson.empty()) j["transfer_function"] = json::parse(s.transferJson);
  j["quality"] = {{"method", s.method}, {"step_voxels", s.step}, {"samples", s.samples},
                  {"format", s.format}};
  j["polar_gap"] = s.polarGap;
  if (!s.iso.empty()) j["isosurfaces"] = {{"surfaces", s.iso}, {"only", s.isoOnly}};
  if (s.sliceHeight) {
    json slice = {{"height_m", *s.sliceHeight}, {"opacity", s.sliceOpacity}};
    if (s.slicePressure) slice["pressure_hpa"] = *s.slicePressure;
    if (s.sliceAboveGround) slice["above_ground"] = true;
    if (!s.sliceTf.empty()) slice["colormap"] = s.sliceTf;
    if (!s.sliceRange.empty()) slice["range"] = s.sliceRange;
    j["slice"] = slice;
  }
  if (!s.section.empty()) {
    json section = {{"points", s.section}, {"opacity", s.sectionOpacity}};
    if (!s.sectionTf.empty()) section["colormap"] = s.sectionTf;
    if (!s.sectionRange.empty()) section["range"] = s.sectionRange;
    j["section"] = section;
  }
  if (!s.field.empty()) {
    json field = {{"variable", s.field}, {"opacity", s.fieldOpacity}};
    if (!s.fieldTf.empty()) field["colormap"] = s.fieldTf;
    if (!s.fieldRange.empty()) field["range"] = s.fieldRange;
    j["field"] = field;
  }
  if (!s.models.empty()) j["models"] = s.models;
  if (!s.streamlines.empty() || !s.trajectories.empty() || !s.barbs.empty()) {
    json wind = json::object();
    if (!s.streamlines.empty()) wind["streamlines"] = s.streamlines;
    if (!s.trajectories.empty()) wind["trajectories"] = s.trajectories;
    if (!s.streamlines.empty() || !s.trajectories.empty()) wind["hours"] = s.lineHours;
    if (!s.barbs.empty()) {
      wind["barbs"] = s.barbs;
      wind["barb_style"] = s.barbStyle;
      wind["barb_spacing_px"] = s.barbSpacing;
    }
    j["wind"] = wind;
  }
  return io::writeFileAtomic(path, j.dump(2) + "\n");
}

namespace {

// The state's optional surfaces and layers: slice, 2D field, section, isosurfaces.
void readSurfaces(const json& j, ViewState& s) {
  if (j.contains("slice")) {
    const json& slice = j.at("slice");
    s.sliceHeight = slice.at("height_m").get<double>();
    if (slice.contains("pressure_hpa")) s.slicePressure = slice.at("pressure_hpa").get<double>();
    s.sliceAboveGround = slice.value("above_ground", false);
    s.sliceOpacity = slice.value("opacity", 1.0);
    s.sliceTf = slice.value("colormap", std::string());
    s.sliceRange = slice.value("range", std::string());
  }
  if (j.contains("field")) {
    const json& field = j.at("field");
    s.field = field.at("variable").get<std::string>();
    s.fieldTf = field.value("colormap", std::string());
    s.fieldRange = field.value("range", std::string());
    s.fieldOpacity = field.value("opacity", 1.0);
  }
  if (j.contains("section")) {
    const json& section = j.at("section");
    s.section = section.at("points").get<std::string>();
    s.sectionTf = section.value("colormap", std::string());
    s.sectionRange = section.value("range", std::string());
    s.sectionOpacity = section.value("opacity", 1.0);
  }
  if (j.contains("isosurfaces")) {
    const json& iso = j.at("isosurfaces");
    s.iso = iso.at("surfaces").get<std::string>();
    s.isoOnly = iso.value("only", false);
  }
}

}  // namespace

Result<ViewState> loadState(const std::string& path) {
  std::ifstream in(path);
  if (!in) return makeError(fmt::format("--state {}: cannot open", path));
  json j;
  try {
    j = json::parse(in);
  } catch (const json::exception& e) {
    return makeError(fmt::format("--state {}: not valid JSON: {}", path, e.what()));
  }
  auto fail = [&](const std::string& what) {
    return makeError(fmt::format("--state {}: {}", path, what));
  };
  // (Looked at by type: json::value() throws when the key holds another type, and these two come
  // before the try below. Found by fuzzing, tests/fuzz/fuzz_view_state.cpp: "format": {...}.)
  const auto format = j.is_object() ? j.find("format") : j.end();
  if (format == j.end() || !format->is_string() || *format != "atmoglobe view state")
    return fail("not an atmoglobe view state (expected \"format\": \"atmoglobe view state\")");
  const auto version = j.find("version");
  if (version == j.end() || !version->is_number_integer() || *version != 1)
    return fail("unsupported version (expected \"version\": 1)");
  ViewState s;
  try {
    s.data = j.value("data", s.data);
    s.grid = j.value("grid", s.grid);
    s.variable = j.value("variable", s.variable);
    s.time = j.value("time", s.time);
    if (j.contains("camera")) {
      const json& c = j.at("camera");
      auto lookAt = geo::LookAt::fromDegrees(c.at("lon_deg").get<double>(),
                                             c.at("lat_deg").get<double>(),
                                             c.at("range_km").get<double>(),
                                             c.value("heading_deg", 0.0), c.value("pitch_deg", -90.0));
      if (!lookAt) return fail("camera: " + lookAt.error().message);
      s.camera = lookAt.value();
    } else {
      return fail("missing \"camera\"");
    }
    s.exaggeration = j.value("vscale", s.exaggeration);
    s.polarGap = j.value("polar_gap", s.polarGap);
    s.layers = j.value("layers", s.layers);
    readSurfaces(j, s);
    if (j.contains("models")) s.models = j.at("models").get<std::vector<std::string>>();
    if (j.contains("wind")) {
      const json& w = j.at("wind");
      s.streamlines = w.value("streamlines", s.streamlines);
      s.trajectories = w.value("trajectories", s.trajectories);
      s.lineHours = w.value("hours", s.lineHours);
      s.barbs = w.value("barbs", s.barbs);
      s.barbStyle = w.value("barb_style", s.barbStyle);
      s.barbSpacing = w.value("barb_spacing_px", s.barbSpacing);
    }
    if (j.contains("transfer_function")) s.transferJson = j.at("transfer_function").dump();
    if (j.contains("quality")) {
      const json& q = j.at("quality");
      s.method = q.value("method", s.method);
      s.step = q.value("step_voxels", s.step);
      s.samples = q.value("samples", s.samples);
      s.format = q.value("format", s.format);
    }
  } catch (const json::exception& e) {
    return fail(std::string("unexpected content: ") + e.what());
  }
  return s;
}

void applyState(const ViewState& s, const CLI::App& c, ViewOptionsText& t) {
  auto unset = [&](const char* option) { return c.count(option) == 0; };
  // An option the file fills remembers where its value came from (validate() names the file
  // when the value is wrong).
  auto filled = [&](const char* option) { t.fromState.push_back(option); };
  if (unset("DATA")) t.data = s.data;
  if (unset("--grid") && !s.grid.empty()) t.volume.grid = s.grid, filled("--grid");
  if (unset("--var")) t.volume.variable = s.variable, filled("--var");
  if (unset("--time")) t.volume.time = s.time, filled("--time");
  if (unset("--camera")) {
    t.camera = fmt::format("{:.10g},{:.10g},{:.10g},{:.10g},{:.10g}",
                           geo::degrees(s.camera.longitudeRadians),
                           geo::degrees(s.camera.latitudeRadians), s.camera.rangeMeters / 1000.0,
                           geo::degrees(s.camera.headingRadians),
                           geo::degrees(s.camera.pitchRadians));
    filled("--camera");
  }
  if (unset("--vscale")) t.exaggeration = s.exaggeration, filled("--vscale");
  if (unset("--layers") && !s.layers.empty()) t.layers = s.layers, filled("--layers");
  if (unset("--tf") && unset("--range") && !s.transferJson.empty())
    t.volume.transferJson = s.transferJson;
  if (unset("--method")) t.volume.method = s.method, filled("--method");
  if (unset("--step")) t.volume.step = s.step, filled("--step");
  if (unset("--samples")) t.volume.samples = s.samples, filled("--samples");
  if (unset("--format")) t.volume.format = s.format, filled("--format");
  if (unset("--polar-gap")) t.volume.polarGap = s.polarGap;
  if (unset("--iso") && !s.iso.empty()) t.volume.iso = s.iso, t.volume.isoGiven = true, filled("--iso");
  if (unset("--iso") && unset("--iso-only")) t.volume.isoOnly = s.isoOnly;
  if (unset("--slice") && unset("--slice-pressure") && unset("--slice-agl") && s.sliceHeight) {
    if (s.slicePressure)
      t.volume.slicePressure = *s.slicePressure, filled("--slice-pressure");
    else if (s.sliceAboveGround)
      t.volume.sliceAgl = *s.sliceHeight, filled("--slice-agl");
    else
      t.volume.slice = *s.sliceHeight, filled("--slice");
    if (unset("--slice-tf")) t.volume.sliceTf = s.sliceTf, filled("--slice-tf");
    if (unset("--slice-range")) t.volume.sliceRange = s.sliceRange, filled("--slice-range");
    if (unset("--slice-opacity")) t.volume.sliceOpacity = s.sliceOpacity, filled("--slice-opacity");
  }
  if (unset("--field") && !s.field.empty()) {
    t.volume.field = s.field, filled("--field");
    if (unset("--field-tf")) t.volume.fieldTf = s.fieldTf, filled("--field-tf");
    if (unset("--field-range")) t.volume.fieldRange = s.fieldRange, filled("--field-range");
    if (unset("--field-opacity")) t.volume.fieldOpacity = s.fieldOpacity, filled("--field-opacity");
  }
  if (unset("--model") && !s.models.empty()) t.globe.models = s.models, filled("--model");
  if (unset("--streamlines") && unset("--trajectories") && (!s.streamlines.empty() || !s.trajectories.empty())) {
    t.lines.streamlines = s.streamlines, t.lines.trajectories = s.trajectories;
    filled(s.streamlines.empty() ? "--trajectories" : "--streamlines");
    if (unset("--line-hours")) t.lines.hours = s.lineHours, filled("--line-hours");
  }
  if (unset("--barbs") && !s.barbs.empty()) {
    t.lines.barbs = s.barbs, filled("--barbs");
    if (unset("--barb-style")) t.lines.barbStyle = s.barbStyle, filled("--barb-style");
    if (unset("--barb-spacing")) t.lines.barbSpacing = s.barbSpacing, filled("--barb-spacing");
  }
  if (unset("--section") && !s.section.empty()) {
    t.volume.section = s.section, filled("--section");
    if (unset("--section-tf")) t.volume.sectionTf = s.sectionTf, filled("--section-tf");
    if (unset("--section-range")) t.volume.sectionRange = s.sectionRange, filled("--section-range");
    if (unset("--section-opacity"))
      t.volume.sectionOpacity = s.sectionOpacity, filled("--section-opacity");
  }
}

Status applyStateFile(const CLI::App& command, ViewOptionsText& text) {
  if (text.statePath.empty()) return Ok{};
  auto state = loadState(text.statePath);
  if (!state) return asFailure(state.error());
  applyState(state.value(), command, text);
  return Ok{};
}

}  // namespace atmo::app
