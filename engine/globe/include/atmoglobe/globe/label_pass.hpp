#pragma once
/** @file
 * Labels and point marks drawn last, in screen space, over the finished frame: text from a
 * baked TrueType font with a dark halo, placed without pile-ups, hidden where the G-buffer has
 * a surface in front of the anchor (a mountain, the far side of the globe).
 */
#include <string>
#include <vector>

#include <glm/vec3.hpp>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/frame/camera_block.hpp"
#include "atmoglobe/geo/camera.hpp"
#include "atmoglobe/gl/context.hpp"
#include "atmoglobe/gl/objects.hpp"
#include "atmoglobe/gl/shader.hpp"

namespace atmo::globe {

/** @brief Where Debian's fonts-dejavu-core installs the label font. */
inline constexpr const char* kDefaultFontPath = "/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf";

/** @brief One mark: a point in the scene with an optional dot and text. */
struct Mark {
  glm::dvec3 positionMeters;  ///< scene position (already at R + h·k)
  std::string text;           ///< may be empty: a dot alone
  glm::vec3 colorLinear{1.0f};
  bool dot = false;
  int priority = 0;
  bool sparse = false;  ///< a background label (LabelCandidate::sparse)
};

struct LabelVertex;  // label_pass.cpp

class LabelPass {
 public:
  /** @brief Without a readable font the pass draws dots only; hasFont() says which. */
  static Result<LabelPass> create(const gl::ShaderLibrary& shaders, const std::string& fontPath,
                                  float pixelHeight = 15.0f);
  bool hasFont() const { return hasFont_; }
  /** @brief Width of @p text in pixels. */
  double measure(const std::string& text) const;
  /**
   * @brief Draws into the bound target (sRGB-encoded RGBA8, origin bottom-left).
   * @p surfacePosition is the G-buffer's camera-relative position target. @p volume, when
   * given, is the volume's premultiplied colour: a mark on the ground under the storm is covered
   * in proportion to the storm's opacity at its anchor, like the lines.
   * @return how many labels were placed.
   */
  std::size_t draw(gl::Device& device, const geo::Camera& camera,
                   const frame::CameraBlock& cameraBlock, const gl::Texture& surfacePosition,
                   const std::vector<Mark>& marks, const gl::Texture* volume = nullptr);

 private:
  // The dots and glyph quads of the marks that show, after placement; @p placedCount: the
  // labels placed.
  std::vector<LabelVertex> vertices(const geo::Camera& camera, const std::vector<Mark>& marks,
                                    std::size_t& placedCount) const;
  struct Glyph {
    float x0, y0, x1, y1;  // atlas pixels
    float xoff, yoff, advance;
  };
  gl::Program program_;
  gl::Texture atlas_;
  gl::Texture clearVolume_;  // 1×1 transparent: no volume drawn
  std::vector<Glyph> glyphs_;  // Latin-1 32…255
  float pixelHeight_ = 15.0f;
  float ascent_ = 12.0f;
  int atlasSize_ = 512;
  bool hasFont_ = false;
};

}  // namespace atmo::globe
