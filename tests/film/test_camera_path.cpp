// Camera paths (issue 15): the file read and refused as specified, and the interpolation's
// promises measured: the pose at a key is the key's camera; C1 in position across keys; the
// short way round for heading; no flip at nadir; full turns; constant speed within 1 %; long
// hops rise; never below the sphere.
#include <catch2/catch.hpp>
#include <cmath>
#include <glm/geometric.hpp>
#include <string>
#include <tuple>

#include "atmoglobe/film/interpolation.hpp"
#include "atmoglobe/geo/earth.hpp"

using namespace atmo;

namespace {

// A path text from key objects (JSON fragments).
std::string pathText(const std::vector<std::string>& keys, const std::string& film = R"({"fps": 10})") {
  std::string out = R"({"format": "atmoglobe camera path", "version": 1, "film": )" + film + R"(, "keys": [)";
  for (std::size_t i = 0; i < keys.size(); ++i) out += (i ? "," : "") + keys[i];
  return out + "]}";
}

std::string key(double t, double lon, double lat, double rangeKm, double heading, double pitch,
                const std::string& extra = "") {
  return "{\"time_s\": " + std::to_string(t) + ", \"camera\": {\"lon_deg\": " + std::to_string(lon) +
         ", \"lat_deg\": " + std::to_string(lat) + ", \"range_km\": " + std::to_string(rangeKm) +
         ", \"heading_deg\": " + std::to_string(heading) + ", \"pitch_deg\": " + std::to_string(pitch) +
         "}" + extra + "}";
}

film::CameraPath parse(const std::string& text) {
  auto p = film::parseCameraPath(text, "test.json");
  INFO((p.ok() ? std::string() : p.error().message));
  REQUIRE(p.ok());
  return p.value();
}

double headingDeg(const film::Pose& p) { return geo::degrees(p.headingRadians); }

}  // namespace

TEST_CASE("a camera path is read, written back, and bad files are refused naming the field",
          "[film]") {
  const auto path = parse(pathText({key(0, -60, 25, 6000, 0, -90, R"(, "data_time": 19, "vscale": 15, "easing": "ease-in-out")"),
                                    key(4, -74.4, 32.3, 800, 30, -40, R"(, "constant_speed": true, "turns": 1)"),
                                    key(8, -74.4, 32.3, 300, 200, -20, R"(, "fov_deg": 60, "data_time": 29)")},
                                   R"({"fps": 24, "size": "640x360"})"));
  REQUIRE(path.keys.size() == 3);
  CHECK(path.film.fps == 24.0);
  CHECK(path.film.widthPx == 640);
  CHECK(path.frameCount() == 8 * 24 + 1);
  CHECK(path.keys[0].easing == film::Easing::EaseInOut);
  CHECK(path.keys[1].constantSpeed);
  CHECK(path.keys[1].turns == 1);
  CHECK_FALSE(path.keys[1].dataTime.has_value());  // inherits keys[0]'s
  CHECK(geo::degrees(path.keys[1].fovRadians) == Approx(45.0));
  const auto again = parse(film::toJson(path));
  REQUIRE(again.keys.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(again.keys[i].timeSeconds == path.keys[i].timeSeconds);
    CHECK(again.keys[i].camera.headingRadians == Approx(path.keys[i].camera.headingRadians).margin(1e-12));
    CHECK(again.keys[i].dataTime == path.keys[i].dataTime);
    CHECK(again.keys[i].easing == path.keys[i].easing);
    CHECK(again.keys[i].turns == path.keys[i].turns);
  }
  const std::pair<std::string, std::string> bad[] = {
      {"{", "not valid JSON"},
      {R"({"format": "atmoglobe view state", "version": 1})", "not a camera path"},
      {pathText({key(0, 0, 0, 100, 0, -90)}), "at least 2"},
      {pathText({key(0, 0, 0, 100, 0, -90), key(0, 1, 0, 100, 0, -90)}), "keys[1].time_s"},
      {pathText({key(0, 0, 0, 100, 0, -90), key(1, 1, 0, 100, 0, -90, R"(, "easing": "bouncy")")}), "keys[1].easing"},
      {pathText({key(0, 0, 95, 100, 0, -90), key(1, 1, 0, 100, 0, -90)}), "keys[0].camera"},
      {pathText({key(0, 0, 0, -5, 0, -90), key(1, 1, 0, 100, 0, -90)}), "range"},
      {pathText({key(0, 0, 0, 100, 0, -90, R"(, "fov_deg": 200)"), key(1, 1, 0, 100, 0, -90)}), "keys[0].fov_deg"},
      {pathText({key(0, 0, 0, 100, 0, -90, R"(, "vscale": 0)"), key(1, 1, 0, 100, 0, -90)}), "keys[0].vscale"},
      {pathText({key(0, 0, 0, 100, 0, -90, R"(, "turns": 1.5)"), key(1, 1, 0, 100, 0, -90)}), "keys[0].turns"},
      {pathText({key(0, 0, 0, 100, 0, -90, R"(, "data_time": -1)"), key(1, 1, 0, 100, 0, -90)}), "keys[0].data_time"},
      {pathText({R"({"time_s": 0, "camera": {"lon_deg": "x", "lat_deg": 0, "range_km": 1}})", key(1, 1, 0, 100, 0, -90)}), "keys[0].camera.lon_deg"},
      {pathText({key(0, 0, 0, 100, 0, -90), key(1, 1, 0, 100, 0, -90)}, R"({"fps": 1000})"), "film.fps"},
  };
  for (const auto& [text, mention] : bad) {
    const auto r = film::parseCameraPath(text, "bad.json");
    INFO(text);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().usage);
    CHECK(r.error().message.find("bad.json") != std::string::npos);
    CHECK(r.error().message.find(mention) != std::string::npos);
  }
}

TEST_CASE("the path passes through its keys, C1 across them", "[film]") {
  const auto path = parse(pathText({key(0, -70, 28, 3000, 0, -70), key(3, -74, 32, 900, 20, -45),
                                    key(5, -76, 33, 500, 40, -30)}));
  const film::PathInterpolator interp(path, 0.0, 1.0);
  // At each key: the key's own camera (1 mm, 1e-9 in direction).
  for (const auto& k : path.keys) {
    const geo::Camera c = geo::Camera::fromLookAt(k.camera, 2, 2, k.fovRadians, 1.0);
    const film::Pose p = interp.at(k.timeSeconds);
    CHECK(glm::length(p.positionMeters - c.positionMeters()) < 1e-3);
    CHECK(glm::length(p.forward - c.forward()) < 1e-9);
    CHECK(glm::length(p.up - c.up()) < 1e-9);
  }
  // Velocity just before and after the middle key (finite differences over 1 ms) agrees to
  // 0.1 % of its size: the one-sided differences' own error at this step is far below.
  const double h = 1e-3, t = 3.0;
  const glm::dvec3 before = (interp.at(t).positionMeters - interp.at(t - h).positionMeters) / h;
  const glm::dvec3 after = (interp.at(t + h).positionMeters - interp.at(t).positionMeters) / h;
  INFO("speed " << glm::length(before) << " m/s, jump " << glm::length(after - before));
  CHECK(glm::length(after - before) < 1e-3 * glm::length(before));
  // Never below the sphere.
  for (int n = 0; n <= 500; ++n) CHECK(interp.at(5.0 * n / 500.0).heightMeters > 0.0);
}

TEST_CASE("heading takes the short way, full turns when asked, and nadir keys do not flip",
          "[film]") {
  // 350° → 10° turns +20°: half way it faces north.
  const auto shortWay = parse(pathText({key(0, -74, 32, 500, 350, -40), key(2, -74, 32, 500, 10, -40)}));
  const film::PathInterpolator a(shortWay, 0.0, 1.0);
  CHECK(headingDeg(a.at(1.0)) == Approx(0.0).margin(0.5));
  for (int n = 0; n <= 100; ++n) {
    const double hd = headingDeg(a.at(2.0 * n / 100.0));
    CHECK((hd >= 349.0 - 360.0 && hd <= 11.0));
  }
  // One full turn on the way from 0° to 0°: half way it faces south.
  const auto turn = parse(pathText({key(0, -74, 32, 500, 0, -40, R"(, "turns": 1)"), key(2, -74, 32, 500, 0, -40)}));
  const film::PathInterpolator b(turn, 0.0, 1.0);
  CHECK(std::abs(headingDeg(b.at(1.0))) == Approx(180.0).margin(0.5));
  CHECK(headingDeg(b.at(0.5)) == Approx(90.0).margin(0.5));
  // Straight down at both keys, headings 0° and 90°: the view turns about the vertical, the
  // up vector sweeps smoothly (no step between samples larger than 4× the mean), and the view
  // stays straight down.
  const auto nadir = parse(pathText({key(0, -74, 32, 800, 0, -90), key(2, -73, 32.5, 800, 90, -90)}));
  const film::PathInterpolator c(nadir, 0.0, 1.0);
  double largest = 0.0, total = 0.0;
  glm::dvec3 previous = c.at(0.0).up;
  for (int n = 1; n <= 200; ++n) {
    const film::Pose p = c.at(2.0 * n / 200.0);
    CHECK(geo::degrees(p.pitchRadians) < -89.0);
    const double step = std::acos(std::clamp(glm::dot(previous, p.up), -1.0, 1.0));
    largest = std::max(largest, step);
    total += step;
    previous = p.up;
  }
  INFO("largest up step " << largest << ", mean " << total / 200.0);
  CHECK(largest < 4.0 * total / 200.0);
}

TEST_CASE("constant-speed segments move evenly, and long hops rise", "[film]") {
  // A descent (range 5 000 → 400 km over 1 000 km of ground) whose plain spline moves
  // unevenly (checked: its frame steps vary by more than 20 %; measured 880 %); with constant speed the
  // distance between frames varies by less than 1 %.
  auto stepSpread = [](const film::PathInterpolator& interp) {
    double lo = 1e300, hi = 0.0;
    for (int n = 0; n < 200; ++n) {
      const double d = glm::length(interp.at(10.0 * (n + 1) / 200.0).positionMeters -
                                   interp.at(10.0 * n / 200.0).positionMeters);
      lo = std::min(lo, d);
      hi = std::max(hi, d);
    }
    return hi / lo - 1.0;
  };
  const auto plain = parse(pathText({key(0, -65, 28, 5000, 0, -80), key(10, -74, 32, 400, 30, -40)}));
  const double uneven = stepSpread(film::PathInterpolator(plain, 0.0, 1.0));
  const auto path = parse(pathText({key(0, -65, 28, 5000, 0, -80, R"(, "constant_speed": true)"),
                                    key(10, -74, 32, 400, 30, -40)}));
  const double even = stepSpread(film::PathInterpolator(path, 0.0, 1.0));
  INFO("frame steps vary by " << uneven << " plain, " << even << " at constant speed");
  CHECK(uneven > 0.2);
  CHECK(even < 0.01);
  // A hop of 5 000 km between two views from 300 km rises to about a quarter of its length.
  const auto hop = parse(pathText({key(0, -30, 20, 300, 0, -60), key(10, 15, 20, 300, 0, -60)}));
  const film::PathInterpolator h(hop, 0.0, 1.0);
  const double mid = h.at(5.0).heightMeters;
  INFO("apex " << mid / 1000.0 << " km");
  CHECK(mid > 1.0e6);
  CHECK(mid < 2.0e6);
}

TEST_CASE("a model track flies through its keys, heading along its way, and bad tracks are refused",
          "[film][model]") {
  // An aircraft from 70°W 30°N at 3 km to 74°W 30°N at 5 km in 4 s, then north to 74°W 32°N.
  const std::string models = R"(, "models": [{"file": "p3.glb", "scale": 2, "keys": [
      {"time_s": 1, "lon_deg": -70, "lat_deg": 30, "alt_m": 3000},
      {"time_s": 5, "lon_deg": -74, "lat_deg": 30, "alt_m": 5000},
      {"time_s": 7, "lon_deg": -74, "lat_deg": 32, "alt_m": 5000, "heading_deg": 10}]}])";
  std::string text = pathText({key(0, -72, 30, 800, 0, -60), key(8, -72, 31, 800, 0, -60)});
  text.insert(text.size() - 1, models);
  const film::CameraPath path = parse(text);
  REQUIRE(path.models.size() == 1);
  const film::ModelTrack& t = path.models[0];
  CHECK(t.file == "p3.glb");
  CHECK(t.scale == 2.0);
  // At each key exactly its place; held before the first and after the last.
  for (const auto& [s, lon, lat, alt] : {std::tuple{1.0, -70.0, 30.0, 3000.0}, {5.0, -74.0, 30.0, 5000.0},
                                         {7.0, -74.0, 32.0, 5000.0}, {0.0, -70.0, 30.0, 3000.0},
                                         {8.0, -74.0, 32.0, 5000.0}}) {
    const film::ModelPose p = film::modelPoseAt(t, s);
    INFO("t = " << s);
    CHECK(p.longitudeDeg == Approx(lon).margin(1e-12));
    CHECK(p.latitudeDeg == Approx(lat).margin(1e-12));
    CHECK(p.altitudeMeters == Approx(alt).margin(1e-9));
  }
  // Half way along the first leg: half way there, heading west (270°, or −90°) along its way.
  const film::ModelPose mid = film::modelPoseAt(t, 3.0);
  CHECK(mid.longitudeDeg == Approx(-72.0));
  CHECK(mid.altitudeMeters == Approx(4000.0));
  CHECK(std::remainder(mid.headingDeg - 270.0, 360.0) == Approx(0.0).margin(1e-9));
  // The second leg runs north; its end key's heading is given but its start's is not: along it.
  CHECK(std::remainder(film::modelPoseAt(t, 6.0).headingDeg, 360.0) == Approx(0.0).margin(1e-9));
  // Across the antimeridian the short way: 179°E to 179°W passes 180°.
  film::ModelTrack across{"a.glb", 1.0, {{0.0, 179.0, 0.0, 0.0, {}, 0, 0}, {2.0, -179.0, 0.0, 0.0, {}, 0, 0}}};
  CHECK(std::abs(film::modelPoseAt(across, 1.0).longitudeDeg) == Approx(180.0));
  CHECK(film::modelPoseAt(across, 1.0).headingDeg == Approx(90.0));
  // Written back and read again, the same track.
  const film::CameraPath again = parse(film::toJson(path));
  REQUIRE(again.models.size() == 1);
  CHECK(again.models[0].keys.size() == 3);
  CHECK(again.models[0].keys[2].headingDeg == 10.0);
  CHECK_FALSE(again.models[0].keys[0].headingDeg.has_value());
  const std::pair<std::string, std::string> bad[] = {
      {R"(, "models": {})", "models: expected an array"},
      {R"(, "models": [{"keys": [{"time_s": 0, "lon_deg": 0, "lat_deg": 0}]}])", "models[0].file"},
      {R"(, "models": [{"file": "a.glb", "keys": []}])", "models[0].keys"},
      {R"(, "models": [{"file": "a.glb", "scale": 0, "keys": [{"time_s": 0, "lon_deg": 0, "lat_deg": 0}]}])", "models[0].scale"},
      {R"(, "models": [{"file": "a.glb", "keys": [{"time_s": 0, "lon_deg": 0, "lat_deg": 95}]}])", "models[0].keys[0].lat_deg"},
      {R"(, "models": [{"file": "a.glb", "keys": [{"time_s": 1, "lon_deg": 0, "lat_deg": 0}, {"time_s": 1, "lon_deg": 1, "lat_deg": 0}]}])", "models[0].keys[1].time_s"},
      {R"(, "models": [{"file": "a.glb", "keys": [{"time_s": 0, "lat_deg": 0}]}])", "models[0].keys[0].lon_deg"},
  };
  for (const auto& [fragment, mention] : bad) {
    std::string b = pathText({key(0, -72, 30, 800, 0, -60), key(8, -72, 31, 800, 0, -60)});
    b.insert(b.size() - 1, fragment);
    const auto r = film::parseCameraPath(b, "bad.json");
    INFO(fragment);
    REQUIRE_FALSE(r.ok());
    CHECK(r.error().message.find(mention) != std::string::npos);
  }
}
