#pragma once
// glTF files made in a test: a box of known size (its base's centre at the origin, +Y up) as
// a .gltf with its .bin beside it, and hooks to break it (tests/globe/test_model.cpp,
// tests/scene/test_model_render.cpp).
#include <array>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace atmo::test {

struct BoxGltf {
  double halfX = 0.5, height = 1.0, halfZ = 0.5;
  std::array<double, 4> colour{0.8, 0.1, 0.1, 1.0};  // linear base colour
  std::vector<float> positions;                      // filled by writeBox when empty
  std::vector<std::uint16_t> indices;
};

/** Writes @p box as @p dir/@p name.gltf and .bin; @p edit changes the JSON before it is written. */
inline std::filesystem::path writeBox(const std::filesystem::path& dir, const std::string& name,
                                      BoxGltf box,
                                      const std::function<void(nlohmann::json&)>& edit = {}) {
  std::filesystem::create_directories(dir);
  if (box.positions.empty()) {
    for (int i = 0; i < 8; ++i) {
      box.positions.push_back(float((i & 1) ? box.halfX : -box.halfX));
      box.positions.push_back(float((i & 2) ? box.height : 0.0));
      box.positions.push_back(float((i & 4) ? box.halfZ : -box.halfZ));
    }
    // Two triangles a face, corners by bit (x 1, y 2, z 4).
    const int faces[6][4] = {{0, 1, 3, 2}, {4, 6, 7, 5}, {0, 4, 5, 1},
                             {2, 3, 7, 6}, {0, 2, 6, 4}, {1, 5, 7, 3}};
    for (const auto& f : faces)
      for (int k : {f[0], f[1], f[2], f[0], f[2], f[3]}) box.indices.push_back(std::uint16_t(k));
  }
  std::vector<char> bin(box.positions.size() * 4 + box.indices.size() * 2);
  std::memcpy(bin.data(), box.positions.data(), box.positions.size() * 4);
  std::memcpy(bin.data() + box.positions.size() * 4, box.indices.data(), box.indices.size() * 2);
  std::ofstream(dir / (name + ".bin"), std::ios::binary).write(bin.data(), std::streamsize(bin.size()));
  const std::size_t posBytes = box.positions.size() * 4;
  nlohmann::json j = {
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", {{{"nodes", {0}}}}},
      {"nodes", {{{"mesh", 0}}}},
      {"meshes", {{{"primitives", {{{"attributes", {{"POSITION", 0}}}, {"indices", 1}, {"material", 0}}}}}}},
      {"materials", {{{"pbrMetallicRoughness", {{"baseColorFactor", box.colour}}}}}},
      {"buffers", {{{"uri", name + ".bin"}, {"byteLength", bin.size()}}}},
      {"bufferViews", {{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", posBytes}},
                       {{"buffer", 0}, {"byteOffset", posBytes}, {"byteLength", box.indices.size() * 2}}}},
      {"accessors", {{{"bufferView", 0}, {"componentType", 5126}, {"count", box.positions.size() / 3},
                      {"type", "VEC3"}},
                     {{"bufferView", 1}, {"componentType", 5123}, {"count", box.indices.size()},
                      {"type", "SCALAR"}}}},
  };
  if (edit) edit(j);
  const auto path = dir / (name + ".gltf");
  std::ofstream(path) << j.dump(1);
  return path;
}

}  // namespace atmo::test
