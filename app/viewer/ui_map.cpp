#include "viewer/ui_map.hpp"

#include <imgui.h>

#include <cstdlib>

#include "atmoglobe/io/atomic_file.hpp"

namespace atmo::app::uimap {

namespace {

struct Map {
  std::string file;
  nlohmann::json frame, written;
};

Map& map() {
  static Map m = [] {
    Map x;
    if (const char* f = std::getenv("ATMOGLOBE_UI_MAP"); f != nullptr) x.file = f;
    return x;
  }();
  return m;
}

}  // namespace

bool enabled() { return !map().file.empty(); }

void beginFrame() {
  if (!enabled()) return;
  map().frame = {{"items", nlohmann::json::object()}, {"state", nlohmann::json::object()}};
}

void mark(const std::string& name) {
  if (!enabled()) return;
  const ImVec2 lo = ImGui::GetItemRectMin(), hi = ImGui::GetItemRectMax();
  map().frame["items"][name] = {lo.x, lo.y, hi.x, hi.y};
}

void state(const std::string& key, nlohmann::json value) {
  if (!enabled()) return;
  map().frame["state"][key] = std::move(value);
}

void endFrame() {
  Map& m = map();
  if (!enabled() || m.frame == m.written) return;
  // A test reads the file while the viewer runs: it is always whole (written aside, renamed).
  if (io::writeFileAtomic(m.file, m.frame.dump())) m.written = m.frame;
}

bool button(const char* label) {
  const bool pressed = ImGui::Button(label);
  mark(label);
  return pressed;
}

bool header(const char* name, int flags) {
  const bool open = ImGui::CollapsingHeader(name, flags);
  if (enabled()) {  // (nothing built when no test asked for the map)
    mark(std::string("header:") + name);
    state(std::string("open:") + name, open);
  }
  return open;
}

}  // namespace atmo::app::uimap
