// glTF models without GL (globe::loadGltf, modelToScene, parseModelOption): a box made here and
// Khronos' BoxTextured from Debian's assimp-testmodels read as the files say; every broken file
// one clear error; the east-north-up placement exact in double precision.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>

#include <glm/geometric.hpp>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/globe/model.hpp"
#include "gltf.hpp"

using namespace atmo;

namespace {

std::filesystem::path dir() { return std::filesystem::temp_directory_path() / "atmoglobe_test_model"; }

std::string errorOf(const std::filesystem::path& path, std::size_t maxTriangles = globe::kMaxModelTriangles) {
  auto m = globe::loadGltf(path.string(), maxTriangles);
  REQUIRE_FALSE(m.ok());
  return m.error().message;
}

}  // namespace

TEST_CASE("a glTF box reads as its file says, with flat normals and its node transform", "[globe][model]") {
  test::BoxGltf box;
  box.halfX = 100.0;
  box.height = 50.0;
  box.halfZ = 20.0;
  const auto plain = test::writeBox(dir(), "box", box);
  auto m = globe::loadGltf(plain.string());
  REQUIRE(m.ok());
  CHECK((*m)->triangles == 12);
  CHECK((*m)->boundsMin.x == Approx(-100.0));
  CHECK((*m)->boundsMax.y == Approx(50.0));
  CHECK((*m)->boundsMax.z == Approx(20.0));
  REQUIRE((*m)->primitives.size() == 1);
  const auto& p = (*m)->primitives[0];
  CHECK(p.baseColor.x == Approx(0.8f));
  // No normals in the file: each triangle's own, unit, along an axis for a box.
  for (const auto& v : p.vertices) {
    CHECK(glm::length(v.normal) == Approx(1.0f));
    CHECK(std::abs(v.normal.x) + std::abs(v.normal.y) + std::abs(v.normal.z) == Approx(1.0f));
  }
  // A node translation moves every vertex.
  const auto moved = test::writeBox(dir(), "moved", box, [](nlohmann::json& j) {
    j["nodes"][0]["translation"] = {0.0, 10.0, 0.0};
  });
  auto mm = globe::loadGltf(moved.string());
  REQUIRE(mm.ok());
  CHECK((*mm)->boundsMin.y == Approx(10.0));
  CHECK((*mm)->boundsMax.y == Approx(60.0));
}

TEST_CASE("Khronos' BoxTextured reads with its texture", "[globe][model]") {
  const std::string glb = "/usr/share/assimp/models/glTF2/BoxTextured-glTF-Binary/BoxTextured.glb";
  REQUIRE(std::filesystem::is_regular_file(glb));  // scripts/deps.sh: assimp-testmodels
  auto m = globe::loadGltf(glb);
  REQUIRE(m.ok());
  CHECK((*m)->triangles == 12);
  REQUIRE((*m)->textures.size() == 1);
  CHECK((*m)->textures[0].width > 0);
  REQUIRE_FALSE((*m)->primitives.empty());
  CHECK((*m)->primitives[0].texture == 0);
  // A unit cube about its centre.
  CHECK(glm::length((*m)->boundsMax - (*m)->boundsMin) == Approx(std::sqrt(3.0)).epsilon(1e-3));
}

TEST_CASE("broken glTF files are one clear error each", "[globe][model]") {
  test::BoxGltf box;
  CHECK(errorOf(dir() / "absent.gltf").find("no such file") != std::string::npos);
  const auto text = dir() / "words.gltf";
  std::filesystem::create_directories(dir());
  std::ofstream(text) << "not json";
  CHECK(errorOf(text).find("not a glTF 2.0 model") != std::string::npos);
  const auto noBuffer = test::writeBox(dir(), "nobuffer", box, [](nlohmann::json& j) {
    j["buffers"][0]["uri"] = "missing.bin";
  });
  CHECK(errorOf(noBuffer).find("not a glTF 2.0 model") != std::string::npos);
  test::BoxGltf badIndex = box;
  badIndex.positions = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  badIndex.indices = {0, 1, 7};
  CHECK(errorOf(test::writeBox(dir(), "badindex", badIndex)).find("index 2 is 7") != std::string::npos);
  test::BoxGltf nan = badIndex;
  nan.indices = {0, 1, 2};
  nan.positions[4] = std::nanf("");
  CHECK(errorOf(test::writeBox(dir(), "nan", nan)).find("not finite") != std::string::npos);
  const auto cycle = test::writeBox(dir(), "cycle", box, [](nlohmann::json& j) {
    j["nodes"] = {{{"mesh", 0}, {"children", {1}}}, {{"children", {0}}}};
  });
  CHECK(errorOf(cycle).find("cycle") != std::string::npos);
  const auto past = test::writeBox(dir(), "past", box, [](nlohmann::json& j) {
    j["accessors"][0]["count"] = 1000;
  });
  CHECK_FALSE(globe::loadGltf(past.string()).ok());
  CHECK(errorOf(test::writeBox(dir(), "many", box), 11).find("more than 11 triangles") != std::string::npos);
  // POSITION as scalars, its buffer as long as they are: refused, not read three a vertex past
  // the buffer's end (fuzz_gltf found it in session 33: an ASan heap overflow).
  const auto scalar = test::writeBox(dir(), "scalar", box, [](nlohmann::json& j) {
    j["accessors"][0]["type"] = "SCALAR";
    j["accessors"][0]["count"] = 24;
  });
  CHECK(errorOf(scalar).find("POSITION has 1 component(s) an element, expected 3") != std::string::npos);
  // The broken files of Debian's assimp-testmodels, each its one line.
  const std::string broken = "/usr/share/assimp/models/glTF2/";
  CHECK(errorOf(broken + "BoxWithInfinites-glTF-Binary/BoxWithInfinites.glb").find("not finite") != std::string::npos);
  CHECK(errorOf(broken + "IndexOutOfRange/IndexOutOfRange.gltf").find("index 0 is 255; the primitive has 24 vertices") != std::string::npos);
  CHECK(errorOf(broken + "RecursiveNodes/RecursiveNodes.gltf").find("cycle") != std::string::npos);
  CHECK(errorOf(broken + "MissingBin/BoxTextured.gltf").find("BoxTextured0.bin") != std::string::npos);
}

TEST_CASE("a model's URIs read only regular files of a bounded size, and textures of a bounded size",
          "[globe][model]") {
  test::BoxGltf box;
  // A device would never end: refused, not read (named relative to the file: tinygltf looks
  // for a URI beside the file only).
  const auto device = test::writeBox(dir(), "device", box, [](nlohmann::json& j) {
    j["buffers"][0]["uri"] = std::filesystem::relative("/dev/zero", dir()).string();
  });
  const std::string deviceError = errorOf(device);
  INFO(deviceError);
  CHECK(deviceError.find("not a regular file") != std::string::npos);
  // A file over kMaxModelFileBytes (sparse: no disk spent) is refused before it is read.
  const auto big = dir() / "big.bin";
  {
    std::ofstream(big).put('x');
    std::filesystem::resize_file(big, globe::kMaxModelFileBytes + 1);
  }
  const auto huge = test::writeBox(dir(), "hugebuffer", box, [&](nlohmann::json& j) {
    j["buffers"][0]["uri"] = big.filename().string();
  });
  CHECK(errorOf(huge).find("larger than 1073741824 bytes") != std::string::npos);
  std::filesystem::remove(big);
  // A PNG whose header declares 12 000 × 12 000 pixels (576 MB decoded, under stb's own 1 GiB
  // bound) in 33 bytes.
  const unsigned char header[] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0, 0, 13,
                                  'I', 'H', 'D', 'R', 0, 0, 0x2e, 0xe0, 0, 0, 0x2e, 0xe0, 8, 6,
                                  0, 0, 0, 0, 0, 0, 0};
  std::ofstream(dir() / "huge.png", std::ios::binary)
      .write(reinterpret_cast<const char*>(header), sizeof header);
  const auto texture = test::writeBox(dir(), "hugetexture", box, [](nlohmann::json& j) {
    j["images"] = {{{"uri", "huge.png"}}};
    j["textures"] = {{{"source", 0}}};
  });
  const std::string textureError = errorOf(texture);
  INFO(textureError);
  CHECK(textureError.find("12000 × 12000 pixels, more than a model's texture may be") !=
        std::string::npos);
}

TEST_CASE("a model stands in its east-north-up frame, exaggerated with the scene", "[globe][model]") {
  globe::ModelPlacement p;
  p.longitudeDeg = -75.0;
  p.latitudeDeg = 35.0;
  p.altitudeMeters = 1000.0;
  const double lon = geo::radians(-75.0), lat = geo::radians(35.0);
  const glm::dvec3 up = geo::surfaceNormal(lon, lat);
  const glm::dvec3 east{-std::sin(lon), std::cos(lon), 0.0};
  const glm::dvec3 north = glm::cross(up, east);
  for (double k : {1.0, 20.0}) {
    const glm::dmat4 m = modelToScene(p, k);
    // The origin at R + 1000·k; +Y up; +Z north at heading 0; +X west.
    CHECK(glm::length(glm::dvec3(m[3]) - up * (geo::kEarthRadiusMeters + 1000.0 * k)) < 1e-6);
    CHECK(glm::length(glm::dvec3(m[1]) - up) < 1e-12);
    CHECK(glm::length(glm::dvec3(m[2]) - north) < 1e-12);
    CHECK(glm::length(glm::dvec3(m[0]) + east) < 1e-12);
  }
  // Heading 90: the front faces east.
  p.headingDeg = 90.0;
  CHECK(glm::length(glm::dvec3(modelToScene(p, 1.0)[2]) - east) < 1e-12);
  // Pitch 90: the front points up.
  p.headingDeg = 0.0;
  p.pitchDeg = 90.0;
  CHECK(glm::length(glm::dvec3(modelToScene(p, 1.0)[2]) - up) < 1e-12);

  auto parsed = globe::parseModelOption("plane.glb@-75,35,3000,90,5,-10,2.5");
  REQUIRE(parsed.ok());
  CHECK(parsed->first == "plane.glb");
  CHECK(parsed->second == globe::ModelPlacement{-75, 35, 3000, 90, 5, -10, 2.5});
  // Measured from the ground: on it, or above or below it; each reads back as written.
  auto ground = globe::parseModelOption("buoy.glb@-75,35,ground");
  REQUIRE(ground.ok());
  CHECK(ground->second.height == globe::HeightReference::Ground);
  auto above = globe::parseModelOption("mast.glb@-75,35,ground+30,10,0,0,2");
  REQUIRE(above.ok());
  CHECK(above->second.height == globe::HeightReference::AboveGround);
  CHECK(above->second.altitudeMeters == 30.0);
  CHECK(above->second.scale == 2.0);
  for (const auto& [file, placed] : {*parsed, *ground, *above})
    CHECK(globe::parseModelOption(globe::formatModelOption(file, placed)).value().second == placed);
  // Standing on a ground 1200 m high at k = 5: clamped at R + 1200·5, above it at R + 1230·5.
  globe::ModelPlacement g = above->second;
  g.groundMeters = 1200.0;
  CHECK(globe::standingMeters(g) == 1230.0);
  CHECK(glm::length(glm::dvec3(modelToScene(g, 5.0)[3])) ==
        Approx(geo::kEarthRadiusMeters + 1230.0 * 5.0).epsilon(1e-15));
  g.height = globe::HeightReference::Ground;
  CHECK(globe::standingMeters(g) == 1200.0);
  for (const char* bad : {"plane.glb", "@1,2,3", "plane.glb@1,2", "plane.glb@1,95,0",
                          "plane.glb@1,2,3,4", "plane.glb@1,2,3,0,0,0,0", "a@1,2,x",
                          "a@1,2,groundx", "a@1,2,ground+", "a@1,2,ground30"}) {
    auto r = globe::parseModelOption(bad);
    INFO(bad);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find("--model") != std::string::npos);
  }
}
