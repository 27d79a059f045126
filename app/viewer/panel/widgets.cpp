#include "viewer/panel/widgets.hpp"

#include <fmt/format.h>
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <ctime>
#include <filesystem>

#include "atmoglobe/io/srgb.hpp"
#include "atmoglobe/volume/transfer_defaults.hpp"

namespace atmo::app {

Histogram histogramOf(const volume::PreparedVolume& v, double lo, double hi, int bins) {
  Histogram h;
  h.lo = lo;
  h.hi = hi;
  h.counts.assign(std::size_t(bins), 0.0);
  if (!(hi > lo)) return h;
  const auto& values = v.values();
  const std::size_t stride = std::max<std::size_t>(1, values.size() / 2000000);
  for (std::size_t i = 0; i < values.size(); i += stride) {
    if (v.validity(i) < 0.5f) continue;
    const double x = (double(values[i]) - lo) / (hi - lo);
    if (x < 0.0 || x > 1.0) continue;
    h.counts[std::min(std::size_t(x * bins), std::size_t(bins - 1))] += 1.0;
  }
  return h;
}

std::array<double, 2> defaultRangeOf(const volume::PreparedVolume& v) {
  const volume::ValueRange r = volume::defaultRange(v);
  if (!std::isfinite(r.min)) return {v.validMin(), v.validMax()};
  return {r.min, r.max > r.min ? r.max : r.min + std::max(std::abs(r.min) * 1e-3, 1e-12)};
}

namespace {

ImU32 srgbColor(const glm::vec4& linear, float alpha) {
  auto enc = [](float c) {
    c = std::clamp(c, 0.0f, 1.0f);
    return c <= 0.0031308f ? c * 12.92f : 1.055f * std::pow(c, 1.0f / 2.4f) - 0.055f;
  };
  return ImGui::ColorConvertFloat4ToU32(ImVec4(enc(linear.x), enc(linear.y), enc(linear.z), alpha));
}

}  // namespace

namespace {

// The colour map presets.
bool editColours(volume::TransferFunction& tf) {
  bool changed = false;
  const auto& names = volume::TransferFunction::presetNames();
  const std::string shown = tf.colormapName().empty() ? "custom" : tf.colormapName();
  if (ImGui::BeginCombo("Colours", shown.c_str())) {
    for (const auto& n : names) {
      if (ImGui::Selectable(n.c_str(), n == tf.colormapName())) {
        tf.setColormap(n);
        changed = true;
      }
    }
    ImGui::EndCombo();
  }
  return changed;
}

// Value range: typed, or from percentiles of the current step.
bool editRange(volume::TransferFunction& tf, TransferEditorState& st,
               const volume::PreparedVolume* current) {
  bool changed = false;
  double range[2] = {tf.minValue(), tf.maxValue()};
  if (ImGui::InputScalarN("Range", ImGuiDataType_Double, range, 2, nullptr, nullptr, "%.4g",
                          ImGuiInputTextFlags_EnterReturnsTrue) &&
      range[1] > range[0]) {
    tf.setRange(range[0], range[1]);
    changed = true;
  }
  if (current != nullptr) {
    if (ImGui::Button("Auto 1-99%")) {
      const auto r = defaultRangeOf(*current);
      tf.setRange(r[0], r[1]);
      changed = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("Full range")) {
      tf.setRange(current->validMin(), current->validMax() > current->validMin()
                                           ? current->validMax()
                                           : current->validMin() + 1.0);
      changed = true;
    }
    ImGui::SameLine();
  }
  ImGui::Checkbox("Log histogram", &st.logHistogram);

  return changed;
}

// The histogram (linear or log counts) and the colour strip along the bottom, behind the curve.
void drawCurveBackground(ImDrawList* draw, ImVec2 p0, ImVec2 size, const Histogram& histogram,
                         const TransferEditorState& st, const volume::TransferFunction& tf) {
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  draw->AddRectFilled(p0, p1, IM_COL32(20, 22, 28, 255));
  double most = 0.0;
  for (double c : histogram.counts) most = std::max(most, st.logHistogram ? std::log1p(c) : c);
  if (most > 0.0) {
    const float w = size.x / float(histogram.counts.size());
    for (std::size_t i = 0; i < histogram.counts.size(); ++i) {
      const double c = st.logHistogram ? std::log1p(histogram.counts[i]) : histogram.counts[i];
      const float h = float(c / most) * size.y;
      draw->AddRectFilled(ImVec2(p0.x + w * float(i), p1.y - h), ImVec2(p0.x + w * float(i + 1), p1.y),
                          IM_COL32(90, 95, 110, 255));
    }
  }
  // The colour strip along the bottom.
  const auto& table = tf.table();
  for (int i = 0; i < 64; ++i) {
    const auto& c = table[std::size_t(i * (volume::TransferFunction::kEntries - 1) / 63)];
    draw->AddRectFilled(ImVec2(p0.x + size.x * float(i) / 64.0f, p1.y - 6.0f),
                        ImVec2(p0.x + size.x * float(i + 1) / 64.0f, p1.y), srgbColor(c, 1.0f));
  }
}

// The opacity curve over the histogram: drag points, double-click to add, right-click to remove.
bool editOpacityCurve(volume::TransferFunction& tf, const Histogram& histogram,
                      TransferEditorState& st) {
  bool changed = false;
  const ImVec2 size(std::max(ImGui::GetContentRegionAvail().x, 220.0f), 130.0f);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  const ImVec2 p1(p0.x + size.x, p0.y + size.y);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  drawCurveBackground(draw, p0, size, histogram, st, tf);
  std::vector<volume::TransferFunction::OpacityStop> stops = tf.opacityStops();
  auto toScreen = [&](const volume::TransferFunction::OpacityStop& s) {
    return ImVec2(p0.x + float(s.x) * size.x,
                  p1.y - std::min(float(s.a) / st.curveTop, 1.0f) * size.y);
  };
  for (std::size_t i = 1; i < stops.size(); ++i)
    draw->AddLine(toScreen(stops[i - 1]), toScreen(stops[i]), IM_COL32(255, 200, 60, 255), 2.0f);
  ImGui::InvisibleButton("curve", size, ImGuiButtonFlags_MouseButtonLeft | ImGuiButtonFlags_MouseButtonRight);
  const ImVec2 mouse = ImGui::GetIO().MousePos;
  const double mx = std::clamp(double((mouse.x - p0.x) / size.x), 0.0, 1.0);
  const double my = std::clamp(double((p1.y - mouse.y) / size.y), 0.0, 1.0) * double(st.curveTop);
  int hovered = -1;
  for (std::size_t i = 0; i < stops.size(); ++i) {
    const ImVec2 q = toScreen(stops[i]);
    const bool near = std::hypot(q.x - mouse.x, q.y - mouse.y) < 7.0f;
    if (near) hovered = int(i);
    draw->AddCircleFilled(q, near || st.dragging == int(i) ? 6.0f : 4.5f, IM_COL32(255, 230, 120, 255));
  }
  if (ImGui::IsItemActivated() && ImGui::IsMouseClicked(ImGuiMouseButton_Left)) st.dragging = hovered;
  if (st.dragging >= 0 && ImGui::IsMouseDown(ImGuiMouseButton_Left) &&
      std::size_t(st.dragging) < stops.size()) {
    // End points keep their x so the curve always spans the range.
    auto& s = stops[std::size_t(st.dragging)];
    if (st.dragging > 0 && std::size_t(st.dragging) + 1 < stops.size())
      s.x = std::clamp(mx, stops[std::size_t(st.dragging) - 1].x, stops[std::size_t(st.dragging) + 1].x);
    s.a = my;
    tf.setOpacity(stops);
    changed = true;
  }
  if (!ImGui::IsMouseDown(ImGuiMouseButton_Left)) st.dragging = -1;
  if (ImGui::IsItemHovered() && ImGui::IsMouseDoubleClicked(ImGuiMouseButton_Left) && hovered < 0) {
    stops.push_back({mx, my});
    tf.setOpacity(stops);
    changed = true;
  }
  if (ImGui::IsItemHovered() && ImGui::IsMouseClicked(ImGuiMouseButton_Right) && hovered > 0 &&
      std::size_t(hovered) + 1 < stops.size()) {
    stops.erase(stops.begin() + hovered);
    tf.setOpacity(stops);
    changed = true;
  }
  ImGui::SliderFloat("Curve top", &st.curveTop, 0.01f, 1.0f, "opacity %.2f/voxel",
                     ImGuiSliderFlags_Logarithmic);
  ImGui::TextDisabled("Drag points, double-click to add, right-click to remove");

  return changed;
}

// Save to and load from a JSON file (docs/RENDERING.md).
bool saveOrLoad(volume::TransferFunction& tf, TransferEditorState& st) {
  bool changed = false;
  char path[512];
  std::snprintf(path, sizeof(path), "%s", st.path.c_str());
  if (ImGui::InputText("TF file", path, sizeof(path))) st.path = path;
  if (ImGui::Button("Save TF")) {
    auto s = tf.save(st.path);
    st.message = s ? "saved " + st.path : s.error().message;
  }
  ImGui::SameLine();
  if (ImGui::Button("Load TF")) {
    auto loaded = volume::TransferFunction::load(st.path, tf.minValue(), tf.maxValue());
    if (loaded) {
      tf = loaded.value();
      changed = true;
      st.message = "loaded " + st.path;
    } else {
      st.message = loaded.error().message;
    }
  }
  if (!st.message.empty()) ImGui::TextWrapped("%s", st.message.c_str());
  return changed;
}

}  // namespace

bool drawTransferEditor(volume::TransferFunction& tf, const Histogram& histogram,
                        TransferEditorState& st, const volume::PreparedVolume* current) {
  bool changed = editColours(tf);
  changed |= editRange(tf, st, current);
  changed |= editOpacityCurve(tf, histogram, st);
  changed |= saveOrLoad(tf, st);
  return changed;
}

bool drawIsoEditor(volume::IsoSettings& iso, const Histogram& histogram,
                   const volume::TransferFunction& tf, IsoEditorState& st) {
  bool changed = false;
  auto& surfaces = iso.surfaces;
  st.selected = std::clamp(st.selected, 0, std::max(int(surfaces.size()) - 1, 0));
  // The histogram strip over the transfer function's range: every surface marked, a click
  // sets the selected one's value (adding one when there is none).
  const ImVec2 size(std::max(ImGui::GetContentRegionAvail().x, 220.0f), 48.0f);
  const ImVec2 p0 = ImGui::GetCursorScreenPos();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  TransferEditorState look;
  drawCurveBackground(draw, p0, size, histogram, look, tf);
  const double lo = tf.minValue(), hi = tf.maxValue();
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    const float x = p0.x + float(std::clamp((surfaces[i].value - lo) / (hi - lo), 0.0, 1.0)) * size.x;
    const glm::vec4 c(glm::vec3(surfaces[i].colorLinear), 1.0f);
    draw->AddLine(ImVec2(x, p0.y), ImVec2(x, p0.y + size.y), srgbColor(c, 1.0f),
                  int(i) == st.selected ? 3.0f : 1.5f);
  }
  ImGui::InvisibleButton("iso-strip", size);
  if (ImGui::IsItemActive() && ImGui::IsMouseDown(ImGuiMouseButton_Left)) {
    const double x = std::clamp(double((ImGui::GetIO().MousePos.x - p0.x) / size.x), 0.0, 1.0);
    if (surfaces.empty()) surfaces.push_back({0.0, volume::isoPaletteColor(0), 1.0});
    surfaces[std::size_t(st.selected)].value = lo + x * (hi - lo);
    changed = true;
  }
  ImGui::TextDisabled("Click the histogram to set the selected surface's value");
  int remove = -1;
  for (std::size_t i = 0; i < surfaces.size(); ++i) {
    ImGui::PushID(int(i));
    auto& s = surfaces[i];
    if (ImGui::RadioButton("##sel", st.selected == int(i))) st.selected = int(i);
    ImGui::SameLine();
    ImGui::SetNextItemWidth(110.0f);
    changed |= ImGui::InputDouble("##value", &s.value, 0.0, 0.0, "%.4g",
                                  ImGuiInputTextFlags_EnterReturnsTrue);
    ImGui::SameLine();
    float rgb[3];
    // The swatch shows and edits sRGB; the surface stores linear RGB.
    for (int c = 0; c < 3; ++c) rgb[c] = float(io::srgbEncode(s.colorLinear[c]));
    if (ImGui::ColorEdit3("##colour", rgb, ImGuiColorEditFlags_NoInputs)) {
      for (int c = 0; c < 3; ++c) s.colorLinear[c] = io::srgbDecode(double(rgb[c]));
      changed = true;
    }
    ImGui::SameLine();
    ImGui::SetNextItemWidth(90.0f);
    float opacity = float(s.opacity);
    if (ImGui::SliderFloat("##opacity", &opacity, 0.05f, 1.0f, "opacity %.2f")) {
      s.opacity = double(opacity);
      changed = true;
    }
    ImGui::SameLine();
    if (ImGui::SmallButton("x")) remove = int(i);
    ImGui::PopID();
  }
  if (remove >= 0) {
    surfaces.erase(surfaces.begin() + remove);
    changed = true;
  }
  if (int(surfaces.size()) < volume::kMaxIsoSurfaces && ImGui::Button("Add surface")) {
    surfaces.push_back({0.5 * (lo + hi), volume::isoPaletteColor(int(surfaces.size())), 1.0});
    st.selected = int(surfaces.size()) - 1;
    changed = true;
  }
  if (!surfaces.empty()) {
    ImGui::SameLine();
    changed |= ImGui::Checkbox("Volume too", &iso.showVolume);
  }
  if (surfaces.empty() && !iso.showVolume) {
    iso.showVolume = true;
    changed = true;
  }
  return changed;
}

namespace {

// A surface's colours (slice, section): a preset, a typed range, or the current step's 1-99 %.
// @p label prefixes each widget ("Slice colours", "Slice range", ...).
bool editSurfaceColours(const char* label, volume::TransferFunction& tf,
                        const volume::PreparedVolume* current) {
  bool changed = false;
  const std::string shown = tf.colormapName().empty() ? "custom" : tf.colormapName();
  if (ImGui::BeginCombo(fmt::format("{} colours", label).c_str(), shown.c_str())) {
    for (const auto& n : volume::TransferFunction::presetNames())
      if (ImGui::Selectable(n.c_str(), n == tf.colormapName())) {
        tf.setColormap(n);
        changed = true;
      }
    ImGui::EndCombo();
  }
  double range[2] = {tf.minValue(), tf.maxValue()};
  if (ImGui::InputScalarN(fmt::format("{} range", label).c_str(), ImGuiDataType_Double, range, 2,
                          nullptr, nullptr, "%.4g", ImGuiInputTextFlags_EnterReturnsTrue) &&
      range[1] > range[0]) {
    tf.setRange(range[0], range[1]);
    changed = true;
  }
  if (current != nullptr && ImGui::Button(fmt::format("{} range 1-99%", label).c_str())) {
    const auto r = defaultRangeOf(*current);
    tf.setRange(r[0], r[1]);
    changed = true;
  }
  return changed;
}

}  // namespace

bool drawSliceEditor(std::optional<volume::Slice>& slice, double bottom, double top,
                     std::array<double, 2> valid, const volume::PreparedVolume* current,
                     std::shared_ptr<const std::vector<float>> ground, double groundLowest) {
  bool changed = false;
  bool on = slice.has_value();
  if (ImGui::Checkbox("Show slice", &on)) {
    if (on) {
      volume::Slice s;
      s.heightMeters = std::clamp(5000.0, bottom, top);
      s.transfer = volume::TransferFunction::preset("viridis", valid[0], valid[1]).value();
      slice = s;
    } else {
      slice.reset();
    }
    changed = true;
  }
  if (!slice) return changed;
  if (slice->pressureHpa) ImGui::Text("At %g hPa (%.0f m)", *slice->pressureHpa, slice->heightMeters);
  if (ground) {
    bool above = slice->groundMeters != nullptr;
    if (ImGui::Checkbox("Above ground", &above)) {
      slice->groundMeters = above ? ground : nullptr;
      slice->pressureHpa.reset();
      changed = true;
    }
  }
  // Above ground from 0 up to where the slice leaves the data over its lowest ground.
  const double lo = slice->groundMeters ? 0.0 : bottom;
  const double hi = slice->groundMeters ? top - groundLowest : top;
  float h = float(slice->heightMeters);
  if (ImGui::SliderFloat(slice->groundMeters ? "Height above ground" : "Height", &h, float(lo),
                         float(hi), "%.0f m")) {
    slice->heightMeters = std::clamp(double(h), lo, hi);
    slice->pressureHpa.reset();  // a height now
    changed = true;
  }
  changed |= editSurfaceColours("Slice", slice->transfer, current);
  float opacity = float(slice->opacity);
  if (ImGui::SliderFloat("Slice opacity", &opacity, float(volume::kSliceOpacityLimits.min),
                         float(volume::kSliceOpacityLimits.max), "%.2f")) {
    slice->opacity = double(opacity);
    changed = true;
  }
  return changed;
}

bool drawSectionEditor(std::optional<volume::Section>& section, SectionEditorState& state,
                       std::array<double, 2> valid, const volume::PreparedVolume* current) {
  bool changed = false;
  ImGui::Checkbox("Pick points (click the globe)", &state.picking);
  if (!section || section->points.empty()) {
    ImGui::TextWrapped(state.picking ? "Click two or more points on the globe: a curtain "
                                       "joins them along great circles."
                                     : "No section. Pick points, or start with --section.");
  }
  if (section) {
    for (std::size_t i = 0; i < section->points.size(); ++i)
      ImGui::Text("P%zu  %.3f, %.3f", i + 1, geo::degrees(section->points[i].longitudeRadians),
                  geo::degrees(section->points[i].latitudeRadians));
    if (section->points.size() >= 2)
      ImGui::Text("%.0f km", volume::pathLengthMeters(section->points) / 1000.0);
    if (ImGui::Button("Remove last")) {
      section->points.pop_back();
      changed = true;
    }
    ImGui::SameLine();
    if (ImGui::Button("Clear")) {
      section.reset();
      return true;
    }
    changed |= editSurfaceColours("Section", section->transfer, current);
    float opacity = float(section->opacity);
    if (ImGui::SliderFloat("Curtain opacity", &opacity, float(volume::kSliceOpacityLimits.min),
                           float(volume::kSliceOpacityLimits.max), "%.2f")) {
      section->opacity = double(opacity);
      changed = true;
    }
    if (section->points.size() >= 2) {
      state.command =
          fmt::format("--points \"{}\"", volume::formatSectionPoints(section->points, 4));
      if (ImGui::Button("Copy the export's --points")) ImGui::SetClipboardText(state.command.c_str());
      ImGui::TextWrapped("atmoglobe section DATA %s --out section.png", state.command.c_str());
    }
  }
  for (const volume::SectionPoint& p : state.pending) {  // clicks on the globe, in order
    if (!section) {
      volume::Section s;
      s.transfer = volume::TransferFunction::preset("viridis", valid[0], valid[1]).value();
      section = s;
    }
    const auto& pts = section->points;
    const double angle = pts.empty() ? 1.0 : volume::centralAngle(pts.back(), p);
    const bool tooClose = angle * geo::kEarthRadiusMeters < 1000.0;
    const bool antipodal = angle > geo::kPi - 1e-3;
    if (!tooClose && !antipodal && pts.size() < volume::kMaxSectionPoints) {
      section->points.push_back(p);
      changed = true;
    }
  }
  state.pending.clear();
  return changed;
}

void drawColorBar(const volume::TransferFunction& tf, const std::string& variable,
                  const std::string& units, float width, float height, float lift) {
  ImDrawList* draw = ImGui::GetForegroundDrawList();
  const float barW = 260.0f, barH = 14.0f;
  const ImVec2 p0(width - barW - 24.0f, height - 46.0f - lift);
  draw->AddRectFilled(ImVec2(p0.x - 8, p0.y - 22), ImVec2(p0.x + barW + 8, p0.y + barH + 22),
                      IM_COL32(0, 0, 0, 150), 4.0f);
  const auto& table = tf.table();
  for (int i = 0; i < 64; ++i) {
    const auto& c = table[std::size_t(i * (volume::TransferFunction::kEntries - 1) / 63)];
    draw->AddRectFilled(ImVec2(p0.x + barW * float(i) / 64.0f, p0.y),
                        ImVec2(p0.x + barW * float(i + 1) / 64.0f, p0.y + barH),
                        srgbColor(c, 1.0f));
  }
  draw->AddRect(p0, ImVec2(p0.x + barW, p0.y + barH), IM_COL32(200, 200, 200, 255));
  const std::string title = units.empty() ? variable : fmt::format("{} ({})", variable, units);
  draw->AddText(ImVec2(p0.x, p0.y - 18.0f), IM_COL32(230, 230, 230, 255), title.c_str());
  const std::string lo = fmt::format("{:.3g}", tf.minValue()), hi = fmt::format("{:.3g}", tf.maxValue());
  draw->AddText(ImVec2(p0.x, p0.y + barH + 3.0f), IM_COL32(230, 230, 230, 255), lo.c_str());
  const float hiW = ImGui::CalcTextSize(hi.c_str()).x;
  draw->AddText(ImVec2(p0.x + barW - hiW, p0.y + barH + 3.0f), IM_COL32(230, 230, 230, 255),
                hi.c_str());
}

std::string uniqueFileName(const std::string& prefix, const std::string& extension) {
  const std::time_t now = std::time(nullptr);
  std::tm local{};
  localtime_r(&now, &local);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", &local);
  std::string name = fmt::format("{}-{}.{}", prefix, stamp, extension);
  for (int n = 2; std::filesystem::exists(name); ++n)
    name = fmt::format("{}-{}-{}.{}", prefix, stamp, n, extension);
  return name;
}

}  // namespace atmo::app
