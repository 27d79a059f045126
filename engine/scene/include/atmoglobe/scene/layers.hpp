#pragma once
/** @file The scene's layers, as the CLI's --layers and state files name them. */
#include <string>
#include <string_view>
#include <vector>

#include "atmoglobe/core/result.hpp"

namespace atmo::scene {

/** @brief One drawable layer. Names are the lower-case enumerator names. */
enum class Layer : unsigned {
  Globe = 1u << 0,       ///< the Earth: a smooth sphere where no terrain tiles are drawn
  Terrain = 1u << 1,     ///< terrain tiles with heights at R + h·k
  Imagery = 1u << 2,     ///< the image draped on the tiles (hypsometric colours without it)
  Coastlines = 1u << 3,  ///< GSHHG shorelines
  Borders = 1u << 4,     ///< GSHHG national borders
  Graticule = 1u << 5,   ///< labelled 10° lon/lat lines
  Track = 1u << 6,       ///< the storm track with hour marks
  Volume = 1u << 7,      ///< the ray-cast spherical volume texture
  Marker = 1u << 8,      ///< a ring at the camera's target point
  Path = 1u << 9,        ///< the viewer's camera path: the eye's way and its keys
  Rivers = 1u << 10,     ///< GSHHG's rivers (WDBII), their classes thinned by distance
};

/** @brief A set of layers. */
class Layers {
 public:
  /** @brief Everything that exists. */
  static Layers all();
  /** @brief What a picture shows by default: everything but the marker, the camera path and
   * the rivers. */
  static Layers defaults();
  /** @brief Parses "a,b,c"; unknown or repeated names are errors that list the valid ones. */
  static Result<Layers> parse(std::string_view list);
  /** @brief The valid names, in drawing order. */
  static const std::vector<std::string>& names();

  bool has(Layer layer) const { return (bits_ & unsigned(layer)) != 0; }
  /** @brief The one layer of a single-layer set (the first in drawing order otherwise). */
  Layer only() const;
  void set(Layer layer, bool on) {
    bits_ = on ? bits_ | unsigned(layer) : bits_ & ~unsigned(layer);
  }
  /** @brief "a,b,c" in drawing order. */
  std::string toString() const;
  bool operator==(const Layers&) const = default;

 private:
  unsigned bits_ = 0;
};

}  // namespace atmo::scene
