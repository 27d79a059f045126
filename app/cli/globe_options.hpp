#pragma once
// The globe's files (terrain, imagery, later vector overlays): options, loading with one warning
// per missing default file (naming the Debian package), and handing them to the renderer.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/film/camera_path.hpp"
#include "atmoglobe/globe/model_pass.hpp"
#include "atmoglobe/globe/terrain.hpp"
#include "atmoglobe/globe/vectors.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/io/raster.hpp"
#include "atmoglobe/scene/renderer.hpp"

namespace atmo::app {

/**
 * Where Debian installs the default scene's files, under /usr/share, or under
 * $ATMOGLOBE_SYSTEM_DATA when set (tests point it at an empty folder to see the scene without
 * the data packages).
 */
std::string systemDataPath(const std::string& underShare);
inline constexpr const char* kEtopo20 = "ferret-vis/data/etopo20.cdf";
inline constexpr const char* kEtopo5 = "ferret-vis/data/etopo5.cdf";
inline constexpr const char* kEarthImage = "xplanet/images/earth.jpg";
inline constexpr const char* kGshhgFolder = "gmt-gshhg";
inline constexpr const char* kLabelFont = "fonts/truetype/dejavu/DejaVuSans.ttf";

struct GlobeOptionsText {
  std::string terrain = "etopo20";
  std::string imagery = "default";
  bool seaFloor = false;
  double maxScreenError = 2.0;
  std::string sun;
  std::string overlay;
  double globeOpacity = 1.0;
  int translucentLayers = 4;  // --translucent-layers (frame::TranslucentLayers::kDefaultLayers)
  // The viewer's panel turns layers on and off: it reads every GSHHG overlay (coastlines,
  // borders, rivers), not only those on at the start.
  bool everyOverlay = false;
  std::vector<std::string> models;  // --model FILE@LON,LAT,ALT_M[,HEADING,PITCH,ROLL[,SCALE]]
  double modelMinPixels = 0.0;      // --model-min-px
};

struct LoadedGlobe {
  std::shared_ptr<const globe::TerrainModel> terrain;  // null: no tiles (plain sphere)
  std::optional<io::Image> imagery;
  // A georeferenced --imagery raster, drawn over `imagery` as tiles; imageryIsRaster: `imagery`
  // is the raster's own reduced copy (a global raster), not the default image under it.
  std::shared_ptr<const io::Raster> imageryRaster;
  bool imageryIsRaster = false;
  std::vector<scene::OverlayLevel> coastlines, borders, rivers;  // finest first
  std::optional<globe::VectorData> overlay;               // --overlay FILE
  std::vector<globe::PlacedModel> models;                 // --model
};

void addGlobeOptions(CLI::App& command, GlobeOptionsText& text);
/** Checks the option values and puts what the frame needs into @p frame. */
Status validateGlobeOptions(const GlobeOptionsText& text, scene::FrameSettings& frame);
/**
 * Loads what the layers need. A default file that is missing is a warning (the scene still
 * renders); a file named on the command line that cannot be read is an error.
 */
Result<LoadedGlobe> loadGlobe(const GlobeOptionsText& text, const scene::Layers& layers);
void applyGlobe(const LoadedGlobe& globe, scene::Renderer& renderer);

/** @brief A camera path's model tracks' files (docs/RECORDING.md: relative to @p pathFile's
 * folder unless absolute), read in order; an error names the path file and the track. */
Result<std::vector<std::shared_ptr<const globe::Model>>> loadTrackModels(
    const film::CameraPath& path, const std::string& pathFile);
/** @brief @p fixed (the --model ones) and each of @p path's tracks' model (@p tracked, as
 * loadTrackModels read them) where its track puts it at film time @p seconds. */
std::vector<globe::PlacedModel> modelsOnFilm(
    std::vector<globe::PlacedModel> fixed, const film::CameraPath& path,
    const std::vector<std::shared_ptr<const globe::Model>>& tracked, double seconds,
    double minimumPixels);

}  // namespace atmo::app
