#pragma once
// Where the panel drew the widgets a test drives, for tests that click them with real X input
// (xdotool under Xvfb: tests/app/path_editor_xvfb.sh). Off unless $ATMOGLOBE_UI_MAP names a
// file; then, after each frame whose map changed, that file holds (written atomically)
//   {"items": {"NAME": [x0, y0, x1, y1], ...}, "state": {"KEY": value, ...}}
// in window pixels (top left 0, 0), for the items drawn that frame.
#include <string>

#include <nlohmann/json.hpp>

namespace atmo::app::uimap {

/** @brief True when $ATMOGLOBE_UI_MAP is set (read once). */
bool enabled();
/** @brief Starts a frame's map. */
void beginFrame();
/** @brief The last ImGui item's rectangle, under @p name. */
void mark(const std::string& name);
/** @brief A value a test checks (keys on the path, playing, the last message...). */
void state(const std::string& key, nlohmann::json value);
/** @brief Writes the map when it differs from the last one written. */
void endFrame();

/** @brief ImGui::Button(@p label), marked under @p label; true when pressed. */
bool button(const char* label);
/** @brief ImGui::CollapsingHeader(@p name, @p flags), marked "header:NAME" with its state
 * "open:NAME"; true when open. */
bool header(const char* name, int flags = 0);

}  // namespace atmo::app::uimap
