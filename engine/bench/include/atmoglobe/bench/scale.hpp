#pragma once
/** @file
 * The scale suite (`bench --suite scale`): one view at three distances over grids from Isabel's
 * 500×500 columns to far larger ones, each drawn as `render` draws it (the level its view wants
 * over the part in view, volume/level_choice.hpp) at each screen-space error, and measured as a
 * user meets it: the time from asking to the first picture (reading, building, preparing,
 * uploading, drawing), the frame after (GPU passes, and the whole frame's wall time), the
 * bytes read from the file and the level cache, the points drawn and the process's memory,
 * and the covered error against the CPU reference of the file's own points (level 0 over the
 * same view). docs/BENCHMARKS.md has the runs; scripts/bench_scale.sh makes the grids.
 */
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/reference/compare.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "atmoglobe/volume/request.hpp"

namespace atmo::bench {

/** @brief What the scale suite runs. */
struct ScaleRequest {
  std::vector<std::string> data;  ///< DATA of each grid, as `render` takes it
  data::OpenOptions open;
  std::string variable;  ///< empty: each grid's data::defaultVariable
  double time = 0.0;
  /** @brief Its transfer function (--tf, --range); by default the variable's over the whole
   * grid's range. */
  volume::TransferRequest transfer;
  /** @brief The three distances from the view's target (far, middle, near), km. */
  std::vector<double> distancesKm = {3000.0, 800.0, 150.0};
  std::vector<double> pixelErrors = {0.5, 1.0, 2.0, 4.0};
  double exaggeration = 5.0;
  int frames = 10;
  int widthPx = 320, heightPx = 240;
  double verticalFovRadians = 0.0;
  /**
   * @brief Rays per pixel side of the pixel-filtered comparison (1: none). A picture drawn
   * from a level whose voxel is below a pixel differs from the one-ray-per-pixel reference of
   * the file's points by the sub-pixel detail that reference aliases; drawn at this many times
   * the size and averaged down (in linear light), both pictures show what a pixel can.
   */
  int supersample = 4;
  /** @brief What a picture's level must fit (render's: its budget at
   * volume::kPictureBytesPerPoint, and the texture limit). */
  volume::LevelLimits limits;
  /** @brief How each picture is drawn, a row each: "levels" (one level over the part in view,
   * as `render` by default) and "bricks" (`render --level bricks`: the pool's pages). */
  std::vector<std::string> drawings = {"levels", "bricks"};
};

/** @brief The views every grid is drawn from: looking at @p target (the first grid's centre of
 * what its transfer function shows), heading 20°, pitch −60°, from each distance ("far",
 * "middle", "near"). */
std::vector<geo::LookAt> scaleViews(const geo::Cartographic& target, const std::vector<double>& km);

/** @brief One grid at one view and screen-space error. */
struct ScaleRow {
  std::string data;
  std::size_t nx = 0, ny = 0, nz = 0;  ///< the file's grid
  std::string view;
  double distanceKm = 0.0, pixelError = 1.0, exaggeration = 1.0;
  int level = 0;
  std::size_t drawnNx = 0, drawnNy = 0, drawnNz = 0;  ///< the grid drawn (level, window)
  bool window = false;                                ///< only the part in view was drawn
  std::uint64_t bytesRead = 0;  ///< read from the file and the level cache for this picture
  double secondsToPicture = 0.0;  ///< asked → first picture drawn (read, build, upload, draw)
  double gpuMs = 0.0;             ///< median GPU time of the passes per frame after it
  double frameMs = 0.0;           ///< median wall time of a whole frame (CPU and GPU)
  std::uint64_t residentBytes = 0, peakResidentBytes = 0;  ///< the process, after the row
  std::size_t referencePoints = 0;  ///< the level-0 points the reference drew from
  reference::ImageError error;      ///< against the level-0 reference, 8-bit units
  /** @brief The same, both drawn at ScaleRequest::supersample times the size and averaged
   * down to it (not measured where supersample is 1). */
  reference::ImageError filteredError;
  /** @brief "levels" or "bricks" (ScaleRequest::drawings); for bricks, `level` is the finest
   * level drawn, `bricks` the bricks the pages read, and bricksPixelError the screen-space
   * error they meet (above pixelError where the budget did not hold what it wanted). */
  std::string drawing = "levels";
  std::size_t bricks = 0;
  double bricksPixelError = 0.0;
};

/** @brief Told after each row. */
using ScaleProgress = std::function<void(std::size_t row, std::size_t rows, const ScaleRow& r)>;

/** @brief Runs the suite with @p renderer (the comparison scene, volume only). */
Result<std::vector<ScaleRow>> runScale(scene::Renderer& renderer, const ScaleRequest& request,
                                       const ScaleProgress& progress);

/** @brief scale.csv: one line per row, named columns. */
std::string scaleCsv(const std::vector<ScaleRow>& rows);
/** @brief scale.md: the rows as a table, and what the targets ask of them (the far
 * view of the largest grid against the smallest's, the error at 1 px). */
std::string scaleMarkdown(const std::vector<ScaleRow>& rows, const std::string& renderer);

}  // namespace atmo::bench
