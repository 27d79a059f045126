#pragma once
/** @file
 * glTF 2.0 models without GL (Debian's tinygltf reads .gltf and .glb): every mesh primitive of
 * the default scene's node tree as indexed triangles in the model's metres, node transforms
 * applied, with normals (flat where the file has none), texture coordinates, base colour and
 * base-colour texture, and alpha mode; and where a model stands on the globe: the local
 * east-north-up frame at its longitude, latitude and altitude, in double precision.
 */
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <glm/mat4x4.hpp>
#include <glm/vec2.hpp>
#include <glm/vec3.hpp>
#include <glm/vec4.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/io/image.hpp"

namespace atmo::globe {

/** @brief The most triangles a model may have (a billion would not be drawn anyway). */
inline constexpr std::size_t kMaxModelTriangles = 20'000'000;
/** @brief The largest model file, and file a model's URIs name, that is read (1 GiB). */
inline constexpr std::uintmax_t kMaxModelFileBytes = std::uintmax_t(1) << 30;
/** @brief The largest texture a model may have: a side (what GPUs take) and pixels in all
 * (256 MiB as RGBA8), checked from the image's header before it is decoded. */
inline constexpr int kMaxTextureSide = 16384;
inline constexpr long kMaxTexturePixels = 64L << 20;

struct ModelVertex {
  glm::vec3 position;  ///< metres, glTF axes (+Y up, +Z the model's front)
  glm::vec3 normal;    ///< unit
  glm::vec2 uv;        ///< base-colour texture coordinate (0 where the file has none)
};

enum class AlphaMode { Opaque, Mask, Blend };

struct ModelPrimitive {
  std::vector<ModelVertex> vertices;
  std::vector<std::uint32_t> indices;  ///< triangles
  glm::vec4 baseColor{1.0f};           ///< linear RGBA factor
  int texture = -1;                    ///< index into Model::textures, -1: none
  AlphaMode alpha = AlphaMode::Opaque;
  float alphaCutoff = 0.5f;
  /** @brief Both sides drawn (every glTF model's primitives, as read); false: the back faces
   * culled, for closed surfaces wound counter-clockwise seen from outside (the lines' tubes,
   * flow/tubes.hpp), which halves what the rasteriser fills. */
  bool doubleSided = true;
};

/** @brief A coarser copy of a model's primitives (levels of detail): its vertices are the
 * model's own, each vertex of the model moved at most cellMeters·√3 (vertex clustering). */
struct ModelLevel {
  double cellMeters = 0.0;  ///< model metres
  std::vector<ModelPrimitive> primitives;
  std::size_t triangles = 0;
};

struct Model {
  std::string path;
  std::vector<ModelPrimitive> primitives;
  std::vector<io::Image> textures;  ///< sRGB RGBA8, rows top first
  glm::dvec3 boundsMin{0.0}, boundsMax{0.0};
  std::size_t triangles = 0;
  /** @brief Coarser levels, finest first, each at most half the triangles of the one before
   * (modelLevels); drawn where a cell's diagonal spans under a pixel (ModelPass). */
  std::vector<ModelLevel> levels;
};

/**
 * @brief Levels of detail of @p model by vertex clustering: for cells of the bounding box's
 * diagonal / 2^k, each cell's vertices become its first one and the triangles that collapse
 * are dropped; a level is kept when it has at most half the triangles of the last kept, down
 * to a few hundred. The surface moves at most a cell's diagonal at each level.
 */
std::vector<ModelLevel> modelLevels(const Model& model);

/**
 * @brief Reads a .gltf or .glb file. Errors (one line, naming the file): missing or corrupt,
 * a buffer it names missing (or not a regular file, or over kMaxModelFileBytes), an accessor
 * out of its buffer, indices past the vertices, a node
 * graph with a cycle, a position not finite, a texture that does not decode, more than
 * @p maxTriangles triangles, no triangles at all.
 */
Result<std::shared_ptr<const Model>> loadGltf(const std::string& path,
                                              std::size_t maxTriangles = kMaxModelTriangles);

/** @brief What a model's altitude is measured from (Cesium's height references): sea level
 * (R + ALT·k), the ground under it (clamped: the terrain's height, ALT unused), or above the
 * ground (the terrain's height + ALT, exaggerated together as the terrain is). */
enum class HeightReference { Sea, Ground, AboveGround };

/** @brief Where a model stands: degrees, metres, degrees (heading clockwise from north, pitch
 * nose up, roll right wing down), a scale factor. */
struct ModelPlacement {
  double longitudeDeg = 0.0, latitudeDeg = 0.0, altitudeMeters = 0.0;
  double headingDeg = 0.0, pitchDeg = 0.0, rollDeg = 0.0;
  double scale = 1.0;
  /** @brief The fewest pixels the model spans on screen (Cesium's minimumPixelSize): farther
   * away it is drawn larger, about its origin, so an aircraft stays visible over a continent.
   * 0: true to scale. */
  double minimumPixels = 0.0;
  HeightReference height = HeightReference::Sea;
  /** @brief The ground's height under the model, metres: the terrain drawn there (its DEM's
   * value; scene::Renderer sets it each frame from the terrain it draws), 0 with none. */
  double groundMeters = 0.0;
  bool operator==(const ModelPlacement&) const = default;
};

/** @brief The model's origin's height above sea level, metres (not exaggerated), by its
 * height reference. */
double standingMeters(const ModelPlacement& placement);

/**
 * @brief Model metres to scene metres (Earth-centred): the model's origin at
 * R + standingMeters·k above (lon, lat); its +Y up, its front (+Z) towards the heading, its −X to the right, then
 * pitched and rolled; scaled. Double precision: the renderer subtracts the eye before floats.
 */
glm::dmat4 modelToScene(const ModelPlacement& placement, double exaggeration);

/** @brief A model where it stands, shown or hidden. */
struct PlacedModel {
  std::shared_ptr<const Model> model;
  ModelPlacement placement;
  bool visible = true;
};

/**
 * @brief modelToScene as @p camera sees it: grown about the model's origin where its bounding
 * sphere would span fewer than ModelPlacement::minimumPixels on screen. The one placement the
 * GPU (ModelPass) and the CPU reference draw.
 */
glm::dmat4 modelToView(const PlacedModel& model, const geo::Camera& camera, double exaggeration);

/**
 * @brief Parses FILE@LON,LAT,ALT_M[,HEADING,PITCH,ROLL[,SCALE]] (the --model option); ALT_M is
 * metres above sea level, or `ground` (on the ground under it) or `ground+M` / `ground-M` (M
 * metres above or below the ground). Errors name the text and what was expected.
 */
Result<std::pair<std::string, ModelPlacement>> parseModelOption(const std::string& text);
/** @brief The --model text of a file and placement: parseModelOption reads it back. */
std::string formatModelOption(const std::string& file, const ModelPlacement& placement);

}  // namespace atmo::globe
