#include "atmoglobe/globe/model.hpp"

#include <fmt/format.h>
#include <stb_image.h>
#include <tiny_gltf.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <optional>
#include <unordered_map>

#include <glm/geometric.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtc/type_ptr.hpp>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/geo/earth.hpp"

namespace atmo::globe {

namespace {

// A node's own transform: its matrix, or translation · rotation · scale.
glm::dmat4 nodeTransform(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) return glm::make_mat4(n.matrix.data());
  glm::dmat4 m(1.0);
  if (n.translation.size() == 3)
    m[3] = glm::dvec4(n.translation[0], n.translation[1], n.translation[2], 1.0);
  if (n.rotation.size() == 4)  // glTF: x, y, z, w
    m = m * glm::mat4_cast(glm::dquat(n.rotation[3], n.rotation[0], n.rotation[1], n.rotation[2]));
  if (n.scale.size() == 3) m = m * glm::scale(glm::dmat4(1.0), glm::dvec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

// The components of an accessor's element i as doubles (normalised integers to 0..1), or an
// error naming what is out of range.
class AccessorReader {
 public:
  // @p components: the fewest the caller reads of an element (POSITION and NORMAL 3, TEXCOORD 2).
  static Result<AccessorReader> make(const tinygltf::Model& m, int index, const std::string& what,
                                     const std::string& path, int components = 1) {
    if (index < 0 || std::size_t(index) >= m.accessors.size())
      return makeError(fmt::format("{}: {} names accessor {}, which is not there", path, what, index));
    AccessorReader r;
    r.a_ = &m.accessors[std::size_t(index)];
    if (r.a_->sparse.isSparse)
      return makeError(fmt::format("{}: {} is a sparse accessor (not read)", path, what));
    if (r.a_->bufferView < 0 || std::size_t(r.a_->bufferView) >= m.bufferViews.size())
      return makeError(fmt::format("{}: {} has no buffer view", path, what));
    const tinygltf::BufferView& v = m.bufferViews[std::size_t(r.a_->bufferView)];
    if (v.buffer < 0 || std::size_t(v.buffer) >= m.buffers.size())
      return makeError(fmt::format("{}: {}'s buffer view names a missing buffer", path, what));
    const auto& data = m.buffers[std::size_t(v.buffer)].data;
    r.components_ = tinygltf::GetNumComponentsInType(std::uint32_t(r.a_->type));
    r.size_ = tinygltf::GetComponentSizeInBytes(std::uint32_t(r.a_->componentType));
    const int stride = r.a_->ByteStride(v);
    if (r.components_ <= 0 || r.size_ <= 0 || stride <= 0)
      return makeError(fmt::format("{}: {} has an unknown component type", path, what));
    if (r.components_ < components)  // (fuzz_gltf found a scalar POSITION read as three)
      return makeError(fmt::format("{}: {} has {} component(s) an element, expected {}", path, what,
                                   r.components_, components));
    r.stride_ = std::size_t(stride);
    const std::size_t first = v.byteOffset + r.a_->byteOffset;
    const std::size_t need = r.a_->count == 0 ? 0
                             : first + (r.a_->count - 1) * r.stride_ + std::size_t(r.components_ * r.size_);
    if (need > data.size() || v.byteOffset + v.byteLength > data.size() || need > v.byteOffset + v.byteLength)
      return makeError(fmt::format("{}: {} runs past its buffer ({} bytes needed, {} there)", path,
                                   what, need, std::min(data.size(), v.byteOffset + v.byteLength)));
    r.base_ = data.data() + first;
    return r;
  }
  std::size_t count() const { return a_->count; }
  int components() const { return components_; }
  double get(std::size_t i, int c) const {
    assert(c < components_);
    const unsigned char* p = base_ + i * stride_ + std::size_t(c * size_);
    const bool norm = a_->normalized;
    switch (a_->componentType) {
      case TINYGLTF_COMPONENT_TYPE_FLOAT: { float f; std::memcpy(&f, p, 4); return double(f); }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: return norm ? *p / 255.0 : double(*p);
      case TINYGLTF_COMPONENT_TYPE_BYTE: { const auto b = std::int8_t(*p); return norm ? std::max(b / 127.0, -1.0) : double(b); }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: { std::uint16_t s; std::memcpy(&s, p, 2); return norm ? s / 65535.0 : double(s); }
      case TINYGLTF_COMPONENT_TYPE_SHORT: { std::int16_t s; std::memcpy(&s, p, 2); return norm ? std::max(s / 32767.0, -1.0) : double(s); }
      case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT: { std::uint32_t u; std::memcpy(&u, p, 4); return double(u); }
      default: return std::numeric_limits<double>::quiet_NaN();
    }
  }

 private:
  const tinygltf::Accessor* a_ = nullptr;
  const unsigned char* base_ = nullptr;
  std::size_t stride_ = 0;
  int components_ = 0, size_ = 0;
};

struct Loader {
  const tinygltf::Model& m;
  const std::string& path;
  std::size_t maxTriangles;
  Model out;

  Status primitive(const tinygltf::Primitive& p, const glm::dmat4& transform) {
    if (p.mode != TINYGLTF_MODE_TRIANGLES) return Ok{};  // points, lines, strips: not drawn
    const auto pos = p.attributes.find("POSITION");
    if (pos == p.attributes.end()) return makeError(fmt::format("{}: a primitive has no POSITION", path));
    auto positions = AccessorReader::make(m, pos->second, "POSITION", path, 3);
    if (!positions) return positions.error();
    ModelPrimitive prim;
    const std::size_t n = positions->count();
    const glm::dmat3 normalMatrix = glm::transpose(glm::inverse(glm::dmat3(transform)));
    std::optional<AccessorReader> normals, uvs;
    if (auto it = p.attributes.find("NORMAL"); it != p.attributes.end()) {
      auto r = AccessorReader::make(m, it->second, "NORMAL", path, 3);
      if (!r) return r.error();
      if (r->count() == n) normals = r.value();
    }
    if (auto it = p.attributes.find("TEXCOORD_0"); it != p.attributes.end()) {
      auto r = AccessorReader::make(m, it->second, "TEXCOORD_0", path, 2);
      if (!r) return r.error();
      if (r->count() == n) uvs = r.value();
    }
    for (std::size_t i = 0; i < n; ++i) {
      const glm::dvec3 local{positions->get(i, 0), positions->get(i, 1), positions->get(i, 2)};
      const glm::dvec3 world = glm::dvec3(transform * glm::dvec4(local, 1.0));
      if (!std::isfinite(world.x) || !std::isfinite(world.y) || !std::isfinite(world.z))
        return makeError(fmt::format("{}: position {} is not finite", path, i));
      ModelVertex v{glm::vec3(world), glm::vec3(0.0f), glm::vec2(0.0f)};
      if (normals) {
        const glm::dvec3 nn = normalMatrix * glm::dvec3(normals->get(i, 0), normals->get(i, 1), normals->get(i, 2));
        const double len = glm::length(nn);
        v.normal = len > 0.0 && std::isfinite(len) ? glm::vec3(nn / len) : glm::vec3(0.0f);
      }
      if (uvs) v.uv = glm::vec2(float(uvs->get(i, 0)), float(uvs->get(i, 1)));
      prim.vertices.push_back(v);
      out.boundsMin = glm::min(out.boundsMin, world);
      out.boundsMax = glm::max(out.boundsMax, world);
    }
    if (p.indices >= 0) {
      auto idx = AccessorReader::make(m, p.indices, "indices", path);
      if (!idx) return idx.error();
      for (std::size_t i = 0; i < idx->count(); ++i) {
        const double v = idx->get(i, 0);
        if (!(v >= 0.0 && v < double(n)))
          return makeError(fmt::format("{}: index {} is {}; the primitive has {} vertices", path, i, v, n));
        prim.indices.push_back(std::uint32_t(v));
      }
    } else {
      for (std::size_t i = 0; i < n; ++i) prim.indices.push_back(std::uint32_t(i));
    }
    prim.indices.resize(prim.indices.size() / 3 * 3);
    out.triangles += prim.indices.size() / 3;
    if (out.triangles > maxTriangles)
      return makeError(fmt::format("{}: more than {} triangles; a model that large is not drawn", path, maxTriangles));
    if (!normals) flatNormals(prim);
    material(p.material, prim);
    out.primitives.push_back(std::move(prim));
    return Ok{};
  }

  // Where the file has no normals: each triangle's own, its vertices unshared.
  static void flatNormals(ModelPrimitive& prim) {
    std::vector<ModelVertex> flat;
    std::vector<std::uint32_t> idx;
    for (std::size_t t = 0; t + 2 < prim.indices.size(); t += 3) {
      ModelVertex a = prim.vertices[prim.indices[t]], b = prim.vertices[prim.indices[t + 1]],
                  c = prim.vertices[prim.indices[t + 2]];
      const glm::vec3 nn = glm::cross(b.position - a.position, c.position - a.position);
      const float len = glm::length(nn);
      const glm::vec3 unit = len > 0.0f ? nn / len : glm::vec3(0.0f, 1.0f, 0.0f);
      for (ModelVertex* v : {&a, &b, &c}) {
        v->normal = unit;
        idx.push_back(std::uint32_t(flat.size()));
        flat.push_back(*v);
      }
    }
    prim.vertices = std::move(flat);
    prim.indices = std::move(idx);
  }

  void material(int index, ModelPrimitive& prim) const {
    if (index < 0 || std::size_t(index) >= m.materials.size()) return;
    const tinygltf::Material& mat = m.materials[std::size_t(index)];
    const auto& f = mat.pbrMetallicRoughness.baseColorFactor;
    if (f.size() == 4) prim.baseColor = glm::vec4(float(f[0]), float(f[1]), float(f[2]), float(f[3]));
    const int tex = mat.pbrMetallicRoughness.baseColorTexture.index;
    if (tex >= 0 && std::size_t(tex) < m.textures.size()) {
      const int source = m.textures[std::size_t(tex)].source;
      if (source >= 0 && std::size_t(source) < m.images.size()) prim.texture = source;
    }
    prim.alpha = mat.alphaMode == "MASK" ? AlphaMode::Mask : mat.alphaMode == "BLEND" ? AlphaMode::Blend : AlphaMode::Opaque;
    prim.alphaCutoff = float(mat.alphaCutoff);
  }

  Status node(int index, const glm::dmat4& parent, std::vector<int>& stack) {
    if (index < 0 || std::size_t(index) >= m.nodes.size())
      return makeError(fmt::format("{}: node {} is not there", path, index));
    if (std::find(stack.begin(), stack.end(), index) != stack.end())
      return makeError(fmt::format("{}: node {} is its own ancestor (the node graph has a cycle)", path, index));
    const tinygltf::Node& n = m.nodes[std::size_t(index)];
    const glm::dmat4 transform = parent * nodeTransform(n);
    if (n.mesh >= 0) {
      if (std::size_t(n.mesh) >= m.meshes.size())
        return makeError(fmt::format("{}: node {} names mesh {}, which is not there", path, index, n.mesh));
      for (const auto& p : m.meshes[std::size_t(n.mesh)].primitives)
        if (auto s = primitive(p, transform); !s) return s;
    }
    stack.push_back(index);
    for (int child : n.children)
      if (auto s = node(child, transform, stack); !s) return s;
    stack.pop_back();
    return Ok{};
  }

  Status textures() {
    for (const tinygltf::Image& img : m.images) {
      if (img.width <= 0 || img.height <= 0 || img.image.empty() || img.bits != 8 ||
          img.component < 1 || img.component > 4)
        return makeError(fmt::format("{}: texture '{}' did not decode to 8-bit pixels", path,
                                     img.uri.empty() ? img.name : img.uri));
      io::Image t(img.width, img.height);
      for (std::size_t i = 0; i < std::size_t(img.width) * std::size_t(img.height); ++i) {
        const unsigned char* s = &img.image[i * std::size_t(img.component)];
        std::uint8_t* d = &t.rgba[4 * i];
        d[0] = s[0];
        d[1] = img.component >= 3 ? s[1] : s[0];
        d[2] = img.component >= 3 ? s[2] : s[0];
        d[3] = img.component == 4 ? s[3] : img.component == 2 ? s[1] : 255;
      }
      out.textures.push_back(std::move(t));
    }
    return Ok{};
  }
};

// What a model file may make tinygltf read: its buffers' and images' URIs only as regular
// files (not a device, a FIFO or /proc: /dev/zero would never end), each no larger than
// kMaxModelFileBytes, read for the size it has.
bool pathExists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);  // (read, readRegularFile says why not)
}
std::string samePath(const std::string& path, void*) { return path; }
bool readRegularFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  std::error_code ec;
  const auto size = std::filesystem::is_regular_file(path, ec) ? std::filesystem::file_size(path, ec)
                                                               : std::uintmax_t(0);
  if (ec || size == 0 || size > kMaxModelFileBytes) {
    if (err)
      *err += size > kMaxModelFileBytes  // (tinygltf names the file before it)
                  ? fmt::format("larger than {} bytes\n", kMaxModelFileBytes)
                  : std::string("not a regular file with data\n");
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  out->resize(std::size_t(size));
  in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size));
  if (!in) {
    if (err) *err += "could not be read\n";
    return false;
  }
  return true;
}
bool writeNothing(std::string* err, const std::string& path, const std::vector<unsigned char>&, void*) {
  if (err) *err += path + ": a model is only read\n";
  return false;
}

// A texture's size from its header before it is decoded (a PNG of a few bytes may declare 10⁹
// pixels): no side over kMaxTextureSide, no more than kMaxTexturePixels; then tinygltf's own
// decoder.
bool loadCheckedImage(tinygltf::Image* image, const int index, std::string* err, std::string* warn,
                      int width, int height, const unsigned char* bytes, int size, void* user) {
  int w = 0, h = 0, components = 0;
  if (stbi_info_from_memory(bytes, size, &w, &h, &components) &&
      (w > kMaxTextureSide || h > kMaxTextureSide ||
       double(w) * double(h) > double(kMaxTexturePixels))) {
    if (err)
      *err += fmt::format("texture {} is {} × {} pixels, more than a model's texture may be "
                          "({} a side, {} in all)\n",
                          index, w, h, kMaxTextureSide, kMaxTexturePixels);
    return false;
  }
  return tinygltf::LoadImageData(image, index, err, warn, width, height, bytes, size, user);
}

}  // namespace

Result<std::shared_ptr<const Model>> loadGltf(const std::string& path, std::size_t maxTriangles) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return makeError(fmt::format("{}: no such file", path));
  tinygltf::TinyGLTF loader;
  loader.SetFsCallbacks({pathExists, samePath, readRegularFile, writeNothing, nullptr});
  loader.SetImageLoader(loadCheckedImage, nullptr);
  if (auto size = std::filesystem::file_size(path, ec); !ec && size > kMaxModelFileBytes)
    return makeError(fmt::format("{}: larger than {} bytes; a model that large is not read", path,
                                 kMaxModelFileBytes));
  tinygltf::Model m;
  std::string err, warn;
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  const bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&m, &err, &warn, path)
                                : loader.LoadASCIIFromFile(&m, &err, &warn, path);
  if (!ok) {
    std::string first = err.substr(0, err.find('\n'));
    return makeError(fmt::format("{}: not a glTF 2.0 model tinygltf reads ({})", path,
                                 first.empty() ? "no reason given" : first));
  }
  Loader l{m, path, maxTriangles, {}};
  l.out.path = path;
  l.out.boundsMin = glm::dvec3(std::numeric_limits<double>::infinity());
  l.out.boundsMax = -l.out.boundsMin;
  if (auto s = l.textures(); !s) return s.error();
  std::vector<int> roots;
  if (m.defaultScene >= 0 && std::size_t(m.defaultScene) < m.scenes.size())
    roots = m.scenes[std::size_t(m.defaultScene)].nodes;
  else if (!m.scenes.empty())
    roots = m.scenes.front().nodes;
  std::vector<int> stack;
  for (int r : roots)
    if (auto s = l.node(r, glm::dmat4(1.0), stack); !s) return s.error();
  if (l.out.triangles == 0) return makeError(fmt::format("{}: no triangles in its scene", path));
  l.out.levels = modelLevels(l.out);
  return std::shared_ptr<const Model>(std::make_shared<Model>(std::move(l.out)));
}

double standingMeters(const ModelPlacement& p) {
  switch (p.height) {
    case HeightReference::Ground: return p.groundMeters;
    case HeightReference::AboveGround: return p.groundMeters + p.altitudeMeters;
    case HeightReference::Sea: break;
  }
  return p.altitudeMeters;
}

namespace {

// @p p with its vertices clustered in cells of @p cell (from @p origin): each cell's first
// vertex stands for all of it, with their mean normal (the shading a pixel over them averages);
// triangles whose corners share a cell are dropped.
ModelPrimitive clustered(const ModelPrimitive& p, const glm::dvec3& origin, double cell) {
  ModelPrimitive out = p;
  out.vertices.clear();
  out.indices.clear();
  std::unordered_map<std::uint64_t, std::uint32_t> cells;
  std::vector<std::uint32_t> rep(p.vertices.size());
  for (std::size_t i = 0; i < p.vertices.size(); ++i) {
    const glm::dvec3 q = glm::floor((glm::dvec3(p.vertices[i].position) - origin) / cell);
    const auto key = (std::uint64_t(std::int64_t(q.x) & 0x1fffff) << 42) |
                     (std::uint64_t(std::int64_t(q.y) & 0x1fffff) << 21) |
                     std::uint64_t(std::int64_t(q.z) & 0x1fffff);
    const auto [it, added] = cells.try_emplace(key, std::uint32_t(out.vertices.size()));
    if (added) {
      out.vertices.push_back(p.vertices[i]);
      out.vertices.back().normal = glm::vec3(0.0f);
    }
    out.vertices[it->second].normal += p.vertices[i].normal;  // the cell's mean normal
    rep[i] = it->second;
  }
  for (ModelVertex& v : out.vertices) {
    const float len = glm::length(v.normal);
    v.normal = len > 0.0f ? v.normal / len : glm::vec3(0.0f, 1.0f, 0.0f);
  }
  for (std::size_t t = 0; t + 2 < p.indices.size(); t += 3) {
    const std::uint32_t a = rep[p.indices[t]], b = rep[p.indices[t + 1]], c = rep[p.indices[t + 2]];
    if (a == b || b == c || a == c) continue;
    out.indices.insert(out.indices.end(), {a, b, c});
  }
  return out;
}

}  // namespace

std::vector<ModelLevel> modelLevels(const Model& model) {
  std::vector<ModelLevel> levels;
  const double diagonal = glm::length(model.boundsMax - model.boundsMin);
  if (!(diagonal > 0.0)) return levels;
  std::size_t last = model.triangles;
  for (int k = 12; k >= 2 && last > 200; --k) {
    ModelLevel level;
    level.cellMeters = diagonal / double(1 << k);
    for (const ModelPrimitive& p : model.primitives) {
      ModelPrimitive c = clustered(p, model.boundsMin, level.cellMeters);
      level.triangles += c.indices.size() / 3;
      level.primitives.push_back(std::move(c));
    }
    if (level.triangles * 2 > last) continue;  // not worth a level
    last = level.triangles;
    levels.push_back(std::move(level));
  }
  return levels;
}

glm::dmat4 modelToScene(const ModelPlacement& p, double exaggeration) {
  const double lon = geo::radians(p.longitudeDeg), lat = geo::radians(p.latitudeDeg);
  const glm::dvec3 up = geo::surfaceNormal(lon, lat);
  const glm::dvec3 east{-std::sin(lon), std::cos(lon), 0.0};
  const glm::dvec3 north = glm::cross(up, east);
  // Heading about up (clockwise seen from above), pitch about the right wing, roll about the nose.
  const double h = geo::radians(p.headingDeg), pi = geo::radians(p.pitchDeg), r = geo::radians(p.rollDeg);
  const glm::dvec3 fwd0 = std::cos(h) * north + std::sin(h) * east;
  const glm::dvec3 right0 = std::cos(h) * east - std::sin(h) * north;
  const glm::dvec3 fwd1 = std::cos(pi) * fwd0 + std::sin(pi) * up;
  const glm::dvec3 up1 = std::cos(pi) * up - std::sin(pi) * fwd0;
  const glm::dvec3 right = std::cos(r) * right0 - std::sin(r) * up1;
  const glm::dvec3 top = std::cos(r) * up1 + std::sin(r) * right0;
  // glTF: +Y up, +Z the front, +X the left (−X to the right).
  glm::dmat4 m(1.0);
  m[0] = glm::dvec4(-right * p.scale, 0.0);
  m[1] = glm::dvec4(top * p.scale, 0.0);
  m[2] = glm::dvec4(fwd1 * p.scale, 0.0);
  m[3] = glm::dvec4(up * (geo::kEarthRadiusMeters + standingMeters(p) * exaggeration), 1.0);
  return m;
}

glm::dmat4 modelToView(const PlacedModel& pm, const geo::Camera& camera, double exaggeration) {
  glm::dmat4 m = modelToScene(pm.placement, exaggeration);
  if (pm.placement.minimumPixels <= 0.0 || !pm.model) return m;
  // Its bounding sphere's span on screen, seen from the eye; grown to the minimum.
  const glm::dvec3 centre =
      glm::dvec3(m * glm::dvec4(0.5 * (pm.model->boundsMin + pm.model->boundsMax), 1.0));
  const double radius =
      0.5 * glm::length(pm.model->boundsMax - pm.model->boundsMin) * pm.placement.scale;
  const double distance = glm::length(centre - camera.positionMeters());
  const double pixelsPerRadian =
      0.5 * double(camera.heightPx()) / std::tan(0.5 * camera.verticalFovRadians());
  const double span = distance > 0.0 ? 2.0 * radius / distance * pixelsPerRadian : 0.0;
  if (span > 0.0 && span < pm.placement.minimumPixels) {
    const double grow = pm.placement.minimumPixels / span;
    for (int c = 0; c < 3; ++c) m[c] *= grow;
  }
  return m;
}

Result<std::pair<std::string, ModelPlacement>> parseModelOption(const std::string& text) {
  const char* expected =
      "FILE@LON,LAT,ALT_M[,HEADING,PITCH,ROLL[,SCALE]] (degrees, metres; ALT_M also ground or "
      "ground+M; scale > 0)";
  const auto at = text.rfind('@');
  if (at == std::string::npos || at == 0)
    return makeUsageError(fmt::format("--model '{}': expected {}", text, expected));
  const std::string file = text.substr(0, at);
  std::string rest = text.substr(at + 1);
  // The altitude's field: a number, or measured from the ground.
  HeightReference height = HeightReference::Sea;
  const auto second = rest.find(',', rest.find(',') + 1);
  if (second != std::string::npos && rest.compare(second + 1, 6, "ground") == 0) {
    const auto end = rest.find(',', second + 1);
    std::string offset = rest.substr(second + 7, end == std::string::npos ? std::string::npos : end - second - 7);
    height = offset.empty() ? HeightReference::Ground : HeightReference::AboveGround;
    if (offset.empty()) {
      offset = "0";
    } else {
      if (offset[0] != '+' && offset[0] != '-')
        return makeUsageError(fmt::format("--model '{}': expected {}", text, expected));
      if (offset[0] == '+') offset.erase(0, 1);
      if (offset.empty() || offset[0] == '+' || offset[0] == '-')
        return makeUsageError(fmt::format("--model '{}': expected {}", text, expected));
    }
    rest = rest.substr(0, second + 1) + offset + (end == std::string::npos ? "" : rest.substr(end));
  }
  const auto commas = std::count(rest.begin(), rest.end(), ',');
  if (commas != 2 && commas != 5 && commas != 6)
    return makeUsageError(fmt::format("--model '{}': expected {}", text, expected));
  auto v = parseNumberList("--model", rest, std::size_t(commas + 1), expected);
  if (!v) return v.error();
  ModelPlacement p;
  p.longitudeDeg = (*v)[0];
  p.latitudeDeg = (*v)[1];
  p.altitudeMeters = (*v)[2];
  p.height = height;
  if (commas >= 5) {
    p.headingDeg = (*v)[3];
    p.pitchDeg = (*v)[4];
    p.rollDeg = (*v)[5];
  }
  if (commas == 6) p.scale = (*v)[6];
  if (std::abs(p.latitudeDeg) > 90.0 || !(p.scale > 0.0) || std::abs(p.altitudeMeters) > 1.0e8)
    return makeUsageError(fmt::format("--model '{}': expected {}", text, expected));
  return std::pair{file, p};
}

std::string formatModelOption(const std::string& file, const ModelPlacement& p) {
  const std::string altitude =
      p.height == HeightReference::Sea      ? fmt::format("{:.10g}", p.altitudeMeters)
      : p.height == HeightReference::Ground ? std::string("ground")
                                            : fmt::format("ground{:+.10g}", p.altitudeMeters);
  return fmt::format("{}@{:.10g},{:.10g},{},{:.10g},{:.10g},{:.10g},{:.10g}", file,
                     p.longitudeDeg, p.latitudeDeg, altitude, p.headingDeg, p.pitchDeg,
                     p.rollDeg, p.scale);
}

}  // namespace atmo::globe
