#include <catch2/catch.hpp>

#include "atmoglobe/scene/layers.hpp"

using atmo::scene::Layer;
using atmo::scene::Layers;

TEST_CASE("layer lists parse, print and reject unknown names", "[scene][layers]") {
  auto l = Layers::parse("graticule,globe");
  REQUIRE(l.ok());
  REQUIRE(l->has(Layer::Globe));
  REQUIRE(l->has(Layer::Graticule));
  REQUIRE_FALSE(l->has(Layer::Marker));
  REQUIRE(l->toString() == "globe,graticule");
  REQUIRE(Layers::parse(Layers::all().toString())->toString() == Layers::all().toString());

  auto bad = Layers::parse("globe,clouds");
  REQUIRE_FALSE(bad.ok());
  REQUIRE(bad.error().message.find("'clouds'") != std::string::npos);
  REQUIRE(bad.error().message.find("graticule") != std::string::npos);  // lists valid names
  REQUIRE_FALSE(Layers::parse("").ok());
  REQUIRE_FALSE(Layers::parse("globe,,marker").ok());
  REQUIRE_FALSE(Layers::parse("globe,globe").ok());
}

TEST_CASE("the camera path layer exists and pictures leave it out by default", "[scene][layers]") {
  const auto parsed = atmo::scene::Layers::parse("globe,path");
  REQUIRE(parsed.ok());
  CHECK(parsed->has(atmo::scene::Layer::Path));
  CHECK_FALSE(atmo::scene::Layers::defaults().has(atmo::scene::Layer::Path));
  CHECK(atmo::scene::Layers::all().has(atmo::scene::Layer::Path));
}
