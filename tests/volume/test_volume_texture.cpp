// The volume texture's residency: a step once on the GPU is never uploaded again while it is
// shown (a new blend fraction uploads nothing, playback moving on uploads one step), staged
// steps are shown only once every texel is there (the frame shows the old steps until then),
// and what the texture holds is the step asked for, read back value for value.
#include <catch2/catch.hpp>
#include <chrono>
#include <memory>
#include <thread>
#include <vector>

#include "atmoglobe/volume/prepared_volume.hpp"
#include "atmoglobe/volume/volume_texture.hpp"
#include "headless.hpp"

using namespace atmo;

namespace {

std::shared_ptr<const volume::PreparedVolume> step(float value) {
  data::Field f{8, 6, 4, std::vector<float>(8 * 6 * 4, value)};
  f.values[0] = value - 1.0f;  // a range, as a real step has
  auto p = volume::PreparedVolume::prepare(f, "step");
  REQUIRE(p.ok());
  return std::make_shared<const volume::PreparedVolume>(std::move(p.value()));
}

// The value channel of the texture's last texel (the step's value everywhere but texel 0).
float lastValue(const gl::Texture& t) {
  const std::vector<float> rgba = t.readRgbaFloat();  // (value, validity, 0, 1) per texel
  return rgba.at(rgba.size() - 4);
}

// Pumps until the staged request is shown (the worker builds a step's texels in well under a
// second for this size); fails after 10 s.
void pumpUntilShown(volume::VolumeTexture& t) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (t.staging()) {
    REQUIRE(std::chrono::steady_clock::now() < until);
    (void)t.pump();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

}  // namespace

TEST_CASE("resident steps are kept: a new fraction uploads nothing, the next pair one step",
          "[volume][texture]") {
  (void)test::device();
  const auto a = step(10.0f), b = step(20.0f), c = step(30.0f);
  const auto f = volume::TextureFormat::R32F;
  volume::VolumeTexture t;
  t.upload({a, b, 0.25}, f, false);
  REQUIRE(t.uploads() == 2);
  t.upload({a, b, 0.75}, f, false);
  CHECK(t.uploads() == 2);  // the same two steps
  CHECK(t.fraction() == 0.75);
  t.upload({b, c, 0.1}, f, false);
  CHECK(t.uploads() == 3);  // b was held already
  CHECK(lastValue(t.values()) == 20.0f);
  CHECK(lastValue(t.nextValues()) == 30.0f);
  // Another format is another texture.
  t.upload({b, c, 0.1}, volume::TextureFormat::R16F, false);
  CHECK(t.uploads() == 5);
}

TEST_CASE("staged steps are shown only once uploaded, and the latest request wins",
          "[volume][texture]") {
  (void)test::device();
  const auto a = step(10.0f), b = step(20.0f), c = step(30.0f), d = step(40.0f);
  const auto f = volume::TextureFormat::R32F;
  volume::VolumeTexture t;
  t.upload({a, b, 0.5}, f, false);
  t.reserveSpare();
  // Resident already: shown at once.
  CHECK(t.stage({a, b, 0.9}, f, false));
  CHECK_FALSE(t.staging());
  CHECK(t.fraction() == 0.9);
  // c is not resident: until its texels are built and uploaded the texture shows a and b.
  const bool atOnce = t.stage({b, c, 0.2}, f, false);
  CHECK_FALSE(atOnce);
  CHECK(t.staging());
  CHECK(t.shown().current == a);
  CHECK(lastValue(t.values()) == 10.0f);
  // A newer request before it lands: the latest wins; c, finished, is dropped unless needed.
  (void)t.stage({c, d, 0.3}, f, false);
  pumpUntilShown(t);
  CHECK(t.shown().current == c);
  CHECK(t.shown().next == d);
  CHECK(lastValue(t.values()) == 30.0f);
  CHECK(lastValue(t.nextValues()) == 40.0f);
  CHECK(t.fraction() == 0.3);
  // A prefetched step is shown with the request that needs it without another upload.
  const std::size_t before = t.uploads();
  const auto e = step(50.0f);
  t.prefetch(e, f, false);
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(10);
  while (t.uploads() == before) {
    REQUIRE(std::chrono::steady_clock::now() < until);
    (void)t.pump();
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  CHECK(t.stage({d, e, 0.5}, f, false));  // both resident: at once
  CHECK(t.uploads() == before + 1);
  CHECK(lastValue(t.nextValues()) == 50.0f);
}
