#include "atmoglobe/film/camera_path.hpp"

#include <fmt/format.h>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::film {

namespace {

using json = nlohmann::ordered_json;

constexpr const char* kFormat = "atmoglobe camera path";

struct EasingName {
  Easing easing;
  const char* name;
};
constexpr EasingName kEasings[] = {{Easing::Linear, "linear"},
                                   {Easing::EaseIn, "ease-in"},
                                   {Easing::EaseOut, "ease-out"},
                                   {Easing::EaseInOut, "ease-in-out"}};

// A finite number at @p key of @p o, or @p fallback when absent; errors name @p where.
Result<double> number(const json& o, const char* key, const std::string& where,
                      std::optional<double> fallback = std::nullopt) {
  if (!o.contains(key)) {
    if (fallback) return *fallback;
    return makeUsageError(fmt::format("{}.{}: missing; expected a number", where, key));
  }
  const json& v = o.at(key);
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    return makeUsageError(fmt::format("{}.{} {}: expected a finite number", where, key, v.dump()));
  return v.get<double>();
}

}  // namespace

const char* toString(Easing e) {
  for (const auto& n : kEasings)
    if (n.easing == e) return n.name;
  return "linear";
}

Result<Easing> parseEasing(const std::string& text) {
  for (const auto& n : kEasings)
    if (text == n.name) return n.easing;
  return makeUsageError(
      fmt::format("'{}': expected linear, ease-in, ease-out or ease-in-out", text));
}

double ease(Easing e, double u) {
  u = std::clamp(u, 0.0, 1.0);
  switch (e) {
    case Easing::Linear:
      return u;
    case Easing::EaseIn:
      return u * u;
    case Easing::EaseOut:
      return u * (2.0 - u);
    case Easing::EaseInOut:
      return u * u * (3.0 - 2.0 * u);
  }
  return u;
}

std::size_t CameraPath::frameCount() const {
  return std::size_t(std::floor(durationSeconds() * film.fps + 1e-9)) + 1;
}

namespace {

// Each part's failure is its message without the file's name, which parseCameraPath puts first.
// The "film" object: frame rate and size.
Result<Film> parseFilm(const json& f, Film film) {
  const auto fail = [](const std::string& what) { return makeUsageError(what); };
  auto fps = number(f, "fps", "film", film.fps);
  if (!fps) return fail(fps.error().message);
  if (!kFpsLimits.contains(*fps))
    return fail(fmt::format("film.fps {}: expected {} .. {}", *fps, kFpsLimits.min, kFpsLimits.max));
  film.fps = *fps;
  if (f.contains("size")) {
    const std::string size = f.at("size").is_string() ? f.at("size").get<std::string>() : "";
    const auto parts = splitList(size, 'x');
    std::optional<long long> w, h;
    if (parts.size() == 2) w = parseInteger(parts[0]), h = parseInteger(parts[1]);
    if (!w || !h || !kFilmSideLimits.contains(*w) || !kFilmSideLimits.contains(*h))
      return fail(fmt::format("film.size {}: expected \"WxH\" in pixels, {} .. {}", f.at("size").dump(),
                              kFilmSideLimits.min, kFilmSideLimits.max));
    film.widthPx = int(*w);
    film.heightPx = int(*h);
  }
  return film;
}

// keys[i], the key before it @p previous (none for the first): times increase, and a key's
// field of view defaults to the one before.
Result<Keyframe> parseKeyframe(const json& k, std::size_t i, const Keyframe* previous) {
  const auto fail = [](const std::string& what) { return makeUsageError(what); };
  const std::string where = fmt::format("keys[{}]", i);
  if (!k.is_object()) return fail(where + ": expected an object");
  Keyframe key;
  auto t = number(k, "time_s", where);
  if (!t) return fail(t.error().message);
  key.timeSeconds = *t;
  if (previous == nullptr && key.timeSeconds < 0.0)
    return fail(fmt::format("{}.time_s {}: expected 0 or more", where, key.timeSeconds));
  if (previous != nullptr && !(key.timeSeconds > previous->timeSeconds))
    return fail(fmt::format("{}.time_s {}: expected more than keys[{}]'s {}", where,
                            key.timeSeconds, i - 1, previous->timeSeconds));
  if (!k.contains("camera") || !k.at("camera").is_object())
    return fail(where + ".camera: missing; expected lon_deg, lat_deg, range_km, heading_deg, pitch_deg");
  const json& c = k.at("camera");
  const std::string cw = where + ".camera";
  double v[6];
  const char* names[6] = {"lon_deg", "lat_deg", "range_km", "heading_deg", "pitch_deg", "roll_deg"};
  const std::optional<double> defaults[6] = {std::nullopt, std::nullopt, std::nullopt, 0.0, -90.0, 0.0};
  for (int n = 0; n < 6; ++n) {
    auto x = number(c, names[n], cw, defaults[n]);
    if (!x) return fail(x.error().message);
    v[n] = *x;
  }
  auto look = geo::LookAt::fromDegrees(v[0], v[1], v[2], v[3], v[4]);
  if (!look) return fail(fmt::format("{}: {}", cw, look.error().message));
  key.camera = look.value();
  if (std::abs(v[5]) > 180.0)
    return fail(fmt::format("{}.roll_deg {}: expected −180 .. 180", cw, v[5]));
  key.rollRadians = geo::radians(v[5]);
  auto fov = number(k, "fov_deg", where,
                    previous == nullptr ? std::optional<double>(45.0)
                           : std::optional<double>(geo::degrees(previous->fovRadians)));
  if (!fov) return fail(fov.error().message);
  if (!kFovDegreesLimits.contains(*fov))
    return fail(fmt::format("{}.fov_deg {}: expected {} .. {}", where, *fov,
                            kFovDegreesLimits.min, kFovDegreesLimits.max));
  key.fovRadians = geo::radians(*fov);
  if (k.contains("data_time")) {
    auto d = number(k, "data_time", where);
    if (!d) return fail(d.error().message);
    if (*d < 0.0) return fail(fmt::format("{}.data_time {}: expected a step of 0 or more", where, *d));
    key.dataTime = *d;
  }
  if (k.contains("vscale")) {
    auto e = number(k, "vscale", where);
    if (!e) return fail(e.error().message);
    if (!geo::isValidExaggeration(*e))
      return fail(fmt::format("{}.vscale {}: expected more than 0, at most {}", where, *e,
                              geo::kMaxExaggeration));
    key.exaggeration = *e;
  }
  if (k.contains("easing")) {
    const json& e = k.at("easing");
    auto easing = parseEasing(e.is_string() ? e.get<std::string>() : e.dump());
    if (!easing) return fail(fmt::format("{}.easing {}", where, easing.error().message));
    key.easing = easing.value();
  }
  if (k.contains("constant_speed")) {
    if (!k.at("constant_speed").is_boolean())
      return fail(fmt::format("{}.constant_speed: expected true or false", where));
    key.constantSpeed = k.at("constant_speed").get<bool>();
  }
  if (k.contains("turns")) {
    const json& n = k.at("turns");
    if (!n.is_number_integer() || !kTurnLimits.contains(n.get<int>()))
      return fail(fmt::format("{}.turns {}: expected a whole number {} .. {}", where, n.dump(),
                              kTurnLimits.min, kTurnLimits.max));
    key.turns = n.get<int>();
  }
  return key;
}

// models[i]: a file, a scale and keys at increasing times, each a place (heading optional).
Result<ModelTrack> parseModelTrack(const json& m, std::size_t i) {
  const auto fail = [](const std::string& what) { return makeUsageError(what); };
  const std::string where = fmt::format("models[{}]", i);
  if (!m.is_object()) return fail(where + ": expected an object");
  ModelTrack track;
  if (!m.contains("file") || !m.at("file").is_string() || m.at("file").get<std::string>().empty())
    return fail(where + ".file: missing; expected the glTF file's path");
  track.file = m.at("file").get<std::string>();
  auto scale = number(m, "scale", where, 1.0);
  if (!scale) return fail(scale.error().message);
  if (!(*scale > 0.0)) return fail(fmt::format("{}.scale {}: expected more than 0", where, *scale));
  track.scale = *scale;
  if (!m.contains("keys") || !m.at("keys").is_array() || m.at("keys").empty())
    return fail(where + ".keys: expected an array of at least 1 key");
  const json& keys = m.at("keys");
  for (std::size_t k = 0; k < keys.size(); ++k) {
    const std::string kw = fmt::format("{}.keys[{}]", where, k);
    if (!keys[k].is_object()) return fail(kw + ": expected an object");
    ModelKey key;
    double* fields[6] = {&key.timeSeconds, &key.longitudeDeg, &key.latitudeDeg,
                         &key.altitudeMeters, &key.pitchDeg, &key.rollDeg};
    const char* names[6] = {"time_s", "lon_deg", "lat_deg", "alt_m", "pitch_deg", "roll_deg"};
    const std::optional<double> defaults[6] = {std::nullopt, std::nullopt, std::nullopt, 0.0, 0.0, 0.0};
    for (int n = 0; n < 6; ++n) {
      auto x = number(keys[k], names[n], kw, defaults[n]);
      if (!x) return fail(x.error().message);
      *fields[n] = *x;
    }
    if (keys[k].contains("heading_deg")) {
      auto h = number(keys[k], "heading_deg", kw);
      if (!h) return fail(h.error().message);
      key.headingDeg = *h;
    }
    if (std::abs(key.latitudeDeg) > 90.0)
      return fail(fmt::format("{}.lat_deg {}: expected −90 .. 90", kw, key.latitudeDeg));
    if (std::abs(key.altitudeMeters) > 1.0e8)
      return fail(fmt::format("{}.alt_m {}: expected within ±1e8 m", kw, key.altitudeMeters));
    if (!track.keys.empty() && !(key.timeSeconds > track.keys.back().timeSeconds))
      return fail(fmt::format("{}.time_s {}: expected more than the key before's {}", kw,
                              key.timeSeconds, track.keys.back().timeSeconds));
    track.keys.push_back(key);
  }
  return track;
}

}  // namespace

ModelPose modelPoseAt(const ModelTrack& track, double seconds) {
  const std::vector<ModelKey>& k = track.keys;
  ModelPose pose;
  if (k.empty()) return pose;
  // The segment [a, b] holding the time (the first or last beyond the keys), and where in it.
  std::size_t b = 1;
  while (b + 1 < k.size() && seconds > k[b].timeSeconds) ++b;
  const ModelKey& ka = k[k.size() == 1 ? 0 : b - 1];
  const ModelKey& kb = k[k.size() == 1 ? 0 : b];
  const double span = kb.timeSeconds - ka.timeSeconds;
  const double u = span > 0.0 ? std::clamp((seconds - ka.timeSeconds) / span, 0.0, 1.0) : 0.0;
  const double dLon = std::remainder(kb.longitudeDeg - ka.longitudeDeg, 360.0);
  const double dLat = kb.latitudeDeg - ka.latitudeDeg;
  pose.longitudeDeg = std::remainder(ka.longitudeDeg + u * dLon, 360.0);
  pose.latitudeDeg = ka.latitudeDeg + u * dLat;
  pose.altitudeMeters = ka.altitudeMeters + u * (kb.altitudeMeters - ka.altitudeMeters);
  pose.pitchDeg = ka.pitchDeg + u * (kb.pitchDeg - ka.pitchDeg);
  pose.rollDeg = ka.rollDeg + u * (kb.rollDeg - ka.rollDeg);
  if (ka.headingDeg && kb.headingDeg) {  // both given: the short way between them
    pose.headingDeg = *ka.headingDeg + u * std::remainder(*kb.headingDeg - *ka.headingDeg, 360.0);
  } else if (dLon != 0.0 || dLat != 0.0) {  // along the way: east and north in the local frame
    const double east = dLon * std::cos(geo::radians(pose.latitudeDeg));
    pose.headingDeg = geo::degrees(std::atan2(east, dLat));
  } else {  // standing still: the one given, else north
    pose.headingDeg = ka.headingDeg.value_or(kb.headingDeg.value_or(0.0));
  }
  return pose;
}

Result<CameraPath> parseCameraPath(const std::string& text, const std::string& source) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    return makeUsageError(fmt::format("{}: not valid JSON: {}", source, e.what()));
  }
  auto fail = [&](const std::string& what) {
    return makeUsageError(fmt::format("{}: {}", source, what));
  };
  if (!j.is_object() || !j.contains("format") || j.at("format") != kFormat)
    return fail(fmt::format("not a camera path (expected \"format\": \"{}\")", kFormat));
  if (!j.contains("version") || j.at("version") != 1) return fail("unsupported version (expected 1)");
  CameraPath path;
  if (j.contains("film")) {
    if (!j.at("film").is_object()) return fail("film: expected an object");
    auto film = parseFilm(j.at("film"), path.film);
    if (!film) return fail(film.error().message);
    path.film = film.value();
  }
  if (!j.contains("keys") || !j.at("keys").is_array() || j.at("keys").size() < 2)
    return fail("keys: expected an array of at least 2 keyframes");
  const json& keys = j.at("keys");
  for (std::size_t i = 0; i < keys.size(); ++i) {
    auto key = parseKeyframe(keys[i], i, path.keys.empty() ? nullptr : &path.keys.back());
    if (!key) return fail(key.error().message);
    path.keys.push_back(key.value());
  }
  if (j.contains("models")) {
    if (!j.at("models").is_array()) return fail("models: expected an array of model tracks");
    for (std::size_t i = 0; i < j.at("models").size(); ++i) {
      auto track = parseModelTrack(j.at("models")[i], i);
      if (!track) return fail(track.error().message);
      path.models.push_back(std::move(track.value()));
    }
  }
  return path;
}

Result<CameraPath> loadCameraPath(const std::string& file) {
  std::ifstream in(file);
  if (!in) return makeError(fmt::format("{}: cannot open", file));
  std::stringstream text;
  text << in.rdbuf();
  return parseCameraPath(text.str(), file);
}

std::string toJson(const CameraPath& path) {
  json j;
  j["format"] = kFormat;
  j["version"] = 1;
  j["film"] = {{"fps", path.film.fps},
               {"size", fmt::format("{}x{}", path.film.widthPx, path.film.heightPx)}};
  json keys = json::array();
  for (const Keyframe& k : path.keys) {
    json o;
    o["time_s"] = k.timeSeconds;
    o["camera"] = {{"lon_deg", geo::degrees(k.camera.longitudeRadians)},
                   {"lat_deg", geo::degrees(k.camera.latitudeRadians)},
                   {"range_km", k.camera.rangeMeters / 1000.0},
                   {"heading_deg", geo::degrees(k.camera.headingRadians)},
                   {"pitch_deg", geo::degrees(k.camera.pitchRadians)},
                   {"roll_deg", geo::degrees(k.rollRadians)}};
    o["fov_deg"] = geo::degrees(k.fovRadians);
    if (k.dataTime) o["data_time"] = *k.dataTime;
    if (k.exaggeration) o["vscale"] = *k.exaggeration;
    o["easing"] = toString(k.easing);
    if (k.constantSpeed) o["constant_speed"] = true;
    if (k.turns != 0) o["turns"] = k.turns;
    keys.push_back(o);
  }
  j["keys"] = keys;
  if (!path.models.empty()) {
    json models = json::array();
    for (const ModelTrack& t : path.models) {
      json mk = json::array();
      for (const ModelKey& k : t.keys) {
        json o = {{"time_s", k.timeSeconds}, {"lon_deg", k.longitudeDeg}, {"lat_deg", k.latitudeDeg},
                  {"alt_m", k.altitudeMeters}, {"pitch_deg", k.pitchDeg}, {"roll_deg", k.rollDeg}};
        if (k.headingDeg) o["heading_deg"] = *k.headingDeg;
        mk.push_back(o);
      }
      models.push_back({{"file", t.file}, {"scale", t.scale}, {"keys", mk}});
    }
    j["models"] = models;
  }
  return j.dump(2) + "\n";
}

}  // namespace atmo::film
