#include "model_hits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/geometric.hpp>
#include <glm/mat4x4.hpp>

#include "atmoglobe/io/srgb.hpp"

namespace atmo::reference {

namespace {

using glm::dvec3;

// The linear value of texel (x, y) of @p image, repeating.
glm::dvec4 texel(const io::Image& image, long x, long y) {
  const long w = image.width, h = image.height;
  x = ((x % w) + w) % w;
  y = ((y % h) + h) % h;
  const std::uint8_t* p = &image.rgba[4 * (std::size_t(y) * std::size_t(w) + std::size_t(x))];
  return {io::srgbDecode(p[0] / 255.0), io::srgbDecode(p[1] / 255.0), io::srgbDecode(p[2] / 255.0),
          p[3] / 255.0};
}

// Bilinear at texture coordinate @p uv (texel centres at half-integers, rows top first as the
// file's image and the GPU's upload).
glm::dvec4 bilinear(const io::Image& image, const glm::dvec2& uv) {
  const double x = uv.x * image.width - 0.5, y = uv.y * image.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const double tx = x - fx, ty = y - fy;
  const long ix = long(fx), iy = long(fy);
  return (1.0 - ty) * ((1.0 - tx) * texel(image, ix, iy) + tx * texel(image, ix + 1, iy)) +
         ty * ((1.0 - tx) * texel(image, ix, iy + 1) + tx * texel(image, ix + 1, iy + 1));
}

// The ray's parameter where it meets the box, or none (slab test).
bool meetsBox(const dvec3& o, const dvec3& d, const dvec3& lo, const dvec3& hi) {
  double t0 = 0.0, t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0.0) {
      if (o[a] < lo[a] || o[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - o[a]) / d[a], tb = (hi[a] - o[a]) / d[a];
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

}  // namespace

ModelTriangles::ModelTriangles(const std::vector<globe::PlacedModel>& models,
                               const geo::Camera& camera, double k) {
  for (const globe::PlacedModel& pm : models) {
    if (!pm.visible || !pm.model) continue;
    const glm::dmat4 m = globe::modelToView(pm, camera, k);
    Box box{dvec3(std::numeric_limits<double>::infinity()),
            dvec3(-std::numeric_limits<double>::infinity()), triangles_.size(), 0};
    for (const globe::ModelPrimitive& p : pm.model->primitives) {
      const io::Image* texture =
          p.texture >= 0 && std::size_t(p.texture) < pm.model->textures.size()
              ? &pm.model->textures[std::size_t(p.texture)]
              : nullptr;
      for (std::size_t i = 0; i + 2 < p.indices.size(); i += 3) {
        const globe::ModelVertex* v[3] = {&p.vertices[p.indices[i]], &p.vertices[p.indices[i + 1]],
                                          &p.vertices[p.indices[i + 2]]};
        dvec3 c[3];
        for (int j = 0; j < 3; ++j) {
          c[j] = dvec3(m * glm::dvec4(dvec3(v[j]->position), 1.0));
          box.lo = glm::min(box.lo, c[j]);
          box.hi = glm::max(box.hi, c[j]);
        }
        triangles_.push_back({c[0], c[1] - c[0], c[2] - c[0], glm::dvec2(v[0]->uv),
                              glm::dvec2(v[1]->uv), glm::dvec2(v[2]->uv), &p, texture});
      }
    }
    box.count = triangles_.size() - box.first;
    if (box.count > 0) boxes_.push_back(box);
  }
}

glm::dvec4 ModelTriangles::colourAt(const Triangle& tri, double u, double v) const {
  glm::dvec4 c = glm::dvec4(tri.primitive->baseColor);
  if (tri.texture && tri.texture->width > 0 && tri.texture->height > 0)
    c *= bilinear(*tri.texture, (1.0 - u - v) * tri.uv0 + u * tri.uv1 + v * tri.uv2);
  return c;
}

ModelReach ModelTriangles::trace(const dvec3& o, const dvec3& d) const {
  ModelReach reach;
  struct Hit {
    double t;
    glm::dvec4 colour;
    bool blend;
  };
  std::vector<Hit> hits;
  for (const Box& box : boxes_) {
    // A margin of a micrometre a kilometre: the box is the corners' own, rounded.
    const dvec3 pad(1e-9 * glm::length(box.hi - box.lo) + 1e-6);
    if (!meetsBox(o, d, box.lo - pad, box.hi + pad)) continue;
    for (std::size_t i = box.first; i < box.first + box.count; ++i) {
      const Triangle& tri = triangles_[i];
      // Möller–Trumbore, both faces.
      const dvec3 p = glm::cross(d, tri.e2);
      const double det = glm::dot(tri.e1, p);
      if (det == 0.0) continue;  // edge-on
      const dvec3 s = o - tri.a;
      const double u = glm::dot(s, p) / det;
      if (u < 0.0 || u > 1.0) continue;
      const dvec3 q = glm::cross(s, tri.e1);
      const double v = glm::dot(d, q) / det;
      if (v < 0.0 || u + v > 1.0) continue;
      const double t = glm::dot(tri.e2, q) / det;
      if (!(t > 0.0)) continue;
      const glm::dvec4 c = colourAt(tri, u, v);
      const globe::AlphaMode mode = tri.primitive->alpha;
      if (mode == globe::AlphaMode::Mask && c.w < double(tri.primitive->alphaCutoff)) continue;
      hits.push_back({t, c, mode == globe::AlphaMode::Blend});
    }
  }
  for (const Hit& h : hits)
    if (!h.blend && (reach.opaqueT < 0.0 || h.t < reach.opaqueT)) {
      reach.opaqueT = h.t;
      reach.opaqueColour = dvec3(h.colour);
    }
  for (const Hit& h : hits)
    if (h.blend && (reach.opaqueT < 0.0 || h.t < reach.opaqueT))
      reach.blends.push_back({h.t, glm::dvec4(dvec3(h.colour) * h.colour.w, h.colour.w)});
  return reach;
}

}  // namespace atmo::reference
