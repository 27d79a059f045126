#pragma once
/** @file
 * Which level of detail (data/levels.hpp) a volume is drawn at (no GL).
 *
 * Two limits, the finer wins where both hold:
 * - what fits: a whole level must fit the memory a command has (the viewer holds more steps of
 *   it than a picture does) and every GL's 3D texture (2048 points per axis, the least GL 4.5
 *   allows); the coarsest level that does not fit is refused before anything is read;
 * - what the view needs (a picture): the coarsest level whose voxel, at the nearest point of
 *   the volume the camera sees, projects to at most the screen-space error asked for
 *   (--pixel-error, 1 px by default). Finer levels add nothing a pixel can show.
 * A grid whose file level fits whole is drawn at level 0, whatever the view: Isabel's pictures
 * are the ones they were. The view coarsens only a grid that could not be drawn whole.
 *
 * A picture of a grid that does not fit whole is drawn at the level its view wants over the
 * part of the grid in view only (a window of its columns, visibleWindow()), where that part
 * fits: a close view of a 1-km run is drawn from the file's own points, a far one from a
 * coarse level. The coarsest whole level must still fit (the viewer and a path need it).
 */
#include <cstddef>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/volume/bounding_mesh.hpp"

namespace atmo::volume {

/** @brief A screen-space error a user may ask for, pixels (--pixel-error). */
inline constexpr Limits<double> kPixelErrorLimits{0.1, 64.0};
inline constexpr double kDefaultPixelError = 1.0;

/** @brief The most points per axis of a 3D texture every GL 4.5 takes (its required minimum of
 * GL_MAX_3D_TEXTURE_SIZE). */
inline constexpr std::size_t kPortableTextureSize = 2048;

/** @brief Bytes a grid point of a whole level costs: the viewer (two steps held and two on
 * their way, as floats, and four textures of a step, which a software GL keeps in CPU memory;
 * memory_plan.hpp) and one picture (its step, its texture, its R8 texels while built). */
inline constexpr std::size_t kViewerBytesPerPoint = 32, kPictureBytesPerPoint = 12;
/** @brief The share of a budget the rest of the process (window, GL, globe, buffers) may take
 * before a level is chosen; the viewer's plan measures it later (memory_plan.hpp). */
inline constexpr double kLevelBaseShare = 0.25;

/** @brief What a whole level may be. */
struct LevelLimits {
  std::size_t mostPoints = 0;      ///< grid points of one step
  std::size_t mostAxisPoints = 0;  ///< points along any axis
  double budgetBytes = 0.0;        ///< where mostPoints came from, for messages
  /** @brief From a budget: (1 − kLevelBaseShare) of it over @p bytesPerPoint; @p
   * mostAxisPoints the texture limit. */
  static LevelLimits of(std::size_t budgetBytes, std::size_t bytesPerPoint,
                        std::size_t mostAxisPoints = kPortableTextureSize);
  bool fits(const data::LevelGrid& g) const;
  /** @brief A grid of these points per axis. */
  bool fits(std::size_t nx, std::size_t ny, std::size_t nz) const;
};

/** @brief What a picture's view needs: the camera, the file's placement, the exaggeration. */
struct ViewNeed {
  geo::Camera camera;
  VolumePlacement placement;
  double exaggeration = 1.0;
  double pixelError = kDefaultPixelError;
  /** @brief Whether the part in view may be drawn alone (not where an extent override moves
   * the grid off its own coordinates). */
  bool window = true;
};

/** @brief A choice made, and why. */
struct LevelChoice {
  int level = 0;
  int finestFitting = 0;  ///< the finest level within the limits
  /** @brief The level the view asked for (the coarsest within its pixel error); −1 without a
   * view, or where the file's level fits whole (the view is then not looked at). */
  int wanted = -1;
  /** @brief The drawn level's largest voxel at the nearest visible point, pixels (0 without a
   * view or where no point of the volume is in view). */
  double voxelPixels = 0.0;
  double nearestMeters = 0.0;  ///< that point's distance from the camera
  data::LevelGrid grid;        ///< the drawn level's grid
  /** @brief The part of the level's columns drawn where it is not all of them (a picture's
   * view of a grid that does not fit whole). */
  std::optional<data::ColumnWindow> window;
  bool forced = false;  ///< the level a user asked for (--level), not chosen
  /** @brief One line: the level, its grid, and which limit chose it. */
  std::string describe(const data::Dataset& fine) const;
};

/**
 * @brief The level to draw @p fine at: the finest within @p limits, coarsened to what @p view
 * needs where one is given and the file's level does not fit. Fails, naming the data, the coarsest
 * level and the limit, where even the coarsest level does not fit; nothing is read.
 */
Result<LevelChoice> chooseLevel(const data::Dataset& fine, const LevelLimits& limits,
                                const std::optional<ViewNeed>& view = std::nullopt);
/**
 * @brief The same for several views drawn from one choice (a camera path's frames): the finest
 * level any of them wants, over the part of the grid any of them sees.
 */
Result<LevelChoice> chooseLevel(const data::Dataset& fine, const LevelLimits& limits,
                                const std::vector<ViewNeed>& views);

/** @brief A dataset seen at the level chosen for it. */
struct LevelledDataset {
  /** @brief What is drawn: the level (the file's own at level 0), through the window where
   * the choice has one. */
  std::shared_ptr<const data::Dataset> dataset;
  /** @brief The level's whole grid (for what spans the data: the storm's track). */
  std::shared_ptr<const data::Dataset> whole;
  LevelChoice choice;
};

/**
 * @brief @p fine at @p forced (a user's --level; checked only against kMostDetailLevel: the
 * texture limit is the GL's to check, and a reference picture may take the file's grid beyond
 * the budget), over the part of it @p views see where that is not all of it; or at the level
 * chooseLevel() gives.
 */
Result<LevelledDataset> datasetAtLevel(std::shared_ptr<const data::Dataset> fine,
                                       const LevelLimits& limits,
                                       const std::vector<ViewNeed>& views = {},
                                       std::optional<int> forced = std::nullopt);

/** @brief The nearest point of a volume in view: its distance and latitude. */
struct NearestPoint {
  double meters = 0.0;
  double latitudeRadians = 0.0;
};
/**
 * @brief The distance from the camera to the nearest point of the volume it sees (inside the
 * frustum and the placement's extent and heights, at exaggeration k), metres, and that
 * point's latitude; nullopt where none is in view. Found along rays through a 33×19 lattice
 * of the picture, each stepped 2 % further at a time from where it enters the top shell to
 * where it meets the bottom one, the distance taken at the step before (low by at most 2 %: a
 * finer level, never a coarser one), and at a 17×17 lattice of the extent's points on both
 * shells, corners included, that are in view and not behind the Earth (a volume smaller than
 * the rays' spacing).
 */
std::optional<NearestPoint> nearestVisiblePoint(const geo::Camera& camera,
                                                const VolumePlacement& placement,
                                                double exaggeration);

/** @brief A box of the file's grid in fractional point indices (x across the seam of a
 * wrapping longitude where x1 ≥ the axis' points: then x runs on modulo the axis). */
struct VisibleBox {
  double x0 = 0.0, x1 = 0.0, y0 = 0.0, y1 = 0.0;
};

/**
 * @brief The part of @p fine's columns the camera can see (inside the frustum, above the
 * Earth's horizon, within the placement's extent and heights): the bounding box, in the file's
 * point indices, of the points along rays through a 65×37 lattice of the picture (each from
 * where it enters the top shell to where it meets the bottom one, 2 % further at a time) and
 * of a 17×17 lattice of the extent's points in view on both shells, widened by a sixteenth of
 * its size on each side for what lies between the rays. Around a wrapping longitude, the
 * shortest arc holding every point. nullopt where none of the volume is in view.
 */
std::optional<VisibleBox> visibleBox(const data::Dataset& fine, const geo::Camera& camera,
                                   const VolumePlacement& placement, double exaggeration);
/** @brief The box holding what any of @p views sees (each with its own exaggeration). */
std::optional<VisibleBox> visibleBox(const data::Dataset& fine, const std::vector<ViewNeed>& views);

/** @brief @p box at level @p g (its points that the box's cells touch, one more each side for
 * the trilinear filter), clamped to the grid; nullopt where that is the whole grid. */
std::optional<data::ColumnWindow> windowAtLevel(const VisibleBox& box, const data::LevelGrid& g);

/** @brief The largest voxel of level @p g of @p placement seen at @p at, pixels. */
double voxelPixels(const data::LevelGrid& g, const VolumePlacement& placement,
                   const geo::Camera& camera, double exaggeration, const NearestPoint& at);

}  // namespace atmo::volume
