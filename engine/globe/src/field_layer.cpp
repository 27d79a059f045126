#include "atmoglobe/globe/field_layer.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "atmoglobe/core/shader_interface.hpp"

namespace atmo::globe {

namespace {

// (value × valid, valid) of each node: what the bilinear filter and the mipmaps average.
std::vector<float> weighted(std::span<const float> values) {
  std::vector<float> texels(2 * values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const bool valid = std::isfinite(values[i]);
    texels[2 * i] = valid ? values[i] : 0.0f;
    texels[2 * i + 1] = valid ? 1.0f : 0.0f;
  }
  return texels;
}

gl::Texture tableTexture(const std::vector<float>& table) {
  gl::Texture t = gl::Texture::create1D(gl::Format::R32F, int(table.size()));
  t.setFilter(gl::Filter::Nearest, gl::Filter::Nearest);  // read with texelFetch
  t.uploadFloat(table, 1);
  return t;
}

// The first node, the span to the last, the first and the last cell of an axis (degrees).
glm::vec4 axisUniform(const std::vector<double>& n) {
  return {float(n.front()), float(n.back() - n.front()), float(n[1] - n[0]),
          float(n[n.size() - 1] - n[n.size() - 2])};
}

}  // namespace

Status FieldLayer::set(const data::SurfaceGrid& grid, FieldValues step, FieldValues next,
                       int maxTextureSize) {
  const std::size_t nx = grid.nx(), ny = grid.ny();
  if (nx < 2 || ny < 2)
    return makeError(fmt::format("field layer: a grid of {}x{} nodes; expected 2 or more an axis",
                                 nx, ny));
  if (maxTextureSize > 0 && (nx > std::size_t(maxTextureSize) || ny > std::size_t(maxTextureSize)))
    return makeError(fmt::format(
        "field layer: the grid {}x{} exceeds this GPU's 2D texture limit of {} points an axis; "
        "expected a grid within it (a subset, e.g. by ncks)",
        nx, ny, maxTextureSize));
  if (!next) next = step;
  if (!step || step->size() != nx * ny || next->size() != nx * ny)
    return makeError(fmt::format("field layer: a step of {} values on a {}x{} grid",
                                 step ? step->size() : 0, nx, ny));
  if (!(grid == grid_) || held_.empty()) {
    held_.clear();
    lonTable_ = tableTexture(data::surfaceAxisTable(grid.lonDeg, grid.wraps));
    latTable_ = tableTexture(data::surfaceAxisTable(grid.latDeg, false));
    grid_ = grid;
  }
  const int levels = 1 + int(std::floor(std::log2(double(std::max(nx, ny)))));
  std::vector<Held> now;
  for (const FieldValues& wanted : {step, next}) {
    if (!now.empty() && now.front().values == wanted) continue;  // one step alone
    auto it = std::find_if(held_.begin(), held_.end(), [&](const Held& h) { return h.values == wanted; });
    if (it != held_.end()) {
      now.push_back(std::move(*it));
      continue;
    }
    Held h{wanted, gl::Texture::create2D(gl::Format::RG32F, int(nx), int(ny), levels)};
    h.texture.uploadFloat(weighted(*wanted), 2);
    h.texture.generateMipmaps();
    h.texture.setFilter(gl::Filter::LinearMipmapLinear, gl::Filter::Linear);
    h.texture.setWrapS(grid.wraps ? gl::Wrap::Repeat : gl::Wrap::ClampToEdge);
    now.push_back(std::move(h));
  }
  held_ = std::move(now);
  return Ok{};
}

void FieldLayer::setColours(const std::vector<glm::vec4>& table, double min, double max) {
  // Linearly filtered and texel-centred, as volume::TransferFunction::evaluate reads its table.
  colours_ = gl::Texture::create1D(gl::Format::RGBA32F, int(table.size()));
  colours_.setFilter(gl::Filter::Linear, gl::Filter::Linear);
  colours_.setWrap(gl::Wrap::ClampToEdge);
  std::vector<float> texels;
  for (const auto& c : table) texels.insert(texels.end(), {c.x, c.y, c.z, 1.0f});
  colours_.uploadFloat(texels, 4);
  min_ = min;
  max_ = max;
}

void FieldLayer::clear() { *this = FieldLayer(); }

std::size_t FieldLayer::bytes() const {
  if (empty()) return 0;
  // Each step's RG32F texels and a third more for the mipmaps, the two index tables, colours.
  const std::size_t step = grid_.nx() * grid_.ny() * 8 * 4 / 3;
  return held_.size() * step + 2 * data::kSurfaceTableSize * 4 +
         (colours_.name() ? std::size_t(colours_.width()) * 16 : 0);
}

void FieldLayer::bind(gl::Program& program, const FieldLayer* layer, const FieldStyle& style) {
  const bool on = layer && !layer->empty() && layer->colours_.name();
  program.set("uField", on ? 1 : 0);
  if (!on) return;
  const data::SurfaceGrid& g = layer->grid_;
  program.set("uFieldLon", axisUniform(g.lonDeg));
  program.set("uFieldLat", axisUniform(g.latDeg));
  program.set("uFieldNodes", glm::vec2(float(g.nx()), float(g.ny())));
  program.set("uFieldWraps", g.wraps ? 1 : 0);
  program.set("uFieldRotated", g.rotation.isIdentity() ? 0 : 1);
  program.set("uFieldGridFromEarth", glm::mat3(g.rotation.toGrid));
  program.set("uFieldRange", glm::vec2(float(layer->min_), float(layer->max_)));
  program.set("uFieldOpacity", float(std::clamp(style.opacity, 0.0, 1.0)));
  program.set("uFieldBlend", float(std::clamp(style.blend, 0.0, 1.0)));
  layer->held_.front().texture.bind(ATMO_FIELD_VALUES);
  layer->held_.back().texture.bind(ATMO_FIELD_VALUES_NEXT);
  layer->lonTable_.bind(ATMO_FIELD_LON);
  layer->latTable_.bind(ATMO_FIELD_LAT);
  layer->colours_.bind(ATMO_FIELD_COLOURS);
}

}  // namespace atmo::globe
