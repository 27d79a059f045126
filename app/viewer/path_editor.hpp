#pragma once
// The viewer's Path section (issue 15): keyframes taken from the current view, edited, played
// and scrubbed in the window, saved and loaded as camera path files (docs/RECORDING.md).
#include <memory>
#include <optional>
#include <string>

#include "atmoglobe/film/interpolation.hpp"
#include "atmoglobe/globe/model.hpp"

namespace atmo::app {

class PathEditor {
 public:
  /** @brief Loads a path file (replacing the keys); the error names the file and field. */
  Status load(const std::string& file);
  /** @brief Plays from the start. */
  void play() {
    playing_ = true;
    filmTime_ = 0.0;
  }
  bool playing() const { return playing_; }
  /**
   * @brief The pose the camera takes this frame, when the path drives it (playing, or just
   * scrubbed): playing moves the film on by @p seconds, or by one frame at the path's fps when
   * @p scripted (so `view --frames N` shows film time (N−1)/fps on its last frame).
   */
  std::optional<film::Pose> pose(double seconds, bool scripted, double dataTime, double exaggeration);
  /**
   * @brief The panel: add a key at @p view (with the data time and k), list and select keys,
   * a key's film time, easing, constant speed, turns; update to the view, delete, move; play,
   * pause and scrub; save and load. @return a key's view to go to, when asked.
   */
  std::optional<geo::LookAt> draw(const geo::LookAt& view, double dataTime, double exaggeration);
  const film::CameraPath& path() const { return path_; }
  /** @brief The loaded path's model tracks' models (loadTrackModels), in its order. */
  const std::vector<std::shared_ptr<const globe::Model>>& trackModels() const { return tracked_; }
  /** @brief The film's time now, seconds on the path's time line. */
  double filmSeconds() const { return path_.keys.empty() ? 0.0 : path_.keys.front().timeSeconds + filmTime_; }
  /** @brief Grows with every change of the keys (for the path layer's line). */
  unsigned revision() const { return revision_; }
  /** @brief The eye's way (lon°, lat°, metres) at 10 points a film second, and each key's eye;
   * empty below 2 keys. */
  std::vector<glm::dvec3> way(double dataTime, double exaggeration);
  std::vector<glm::dvec3> keyEyes(double dataTime, double exaggeration);

 private:
  std::optional<geo::LookAt> drawSelectedKey(const geo::LookAt& view, double dataTime,
                                             double exaggeration);
  void drawPlayback();
  void drawFile();
  // The interpolator of the current keys, made when first needed after a change.
  const film::PathInterpolator& interpolator(double dataTime, double exaggeration) {
    if (!interp_) interp_.emplace(path_, dataTime, exaggeration);
    return *interp_;
  }
  void changed() {
    interp_.reset();
    ++revision_;
  }
  unsigned revision_ = 0;
  film::CameraPath path_;
  std::vector<std::shared_ptr<const globe::Model>> tracked_;  // path_.models' files
  std::optional<film::PathInterpolator> interp_;
  int selected_ = -1;
  bool playing_ = false, scrubbed_ = false, firstScripted_ = true;
  double filmTime_ = 0.0;  // from the first key
  std::string file_ = "path.json";
  std::string message_;
};

}  // namespace atmo::app
