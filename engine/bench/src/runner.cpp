#include "atmoglobe/bench/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/volume/cartesian.hpp"

namespace atmo::bench {

namespace {

// The Cartesian baseline is resampled once per exaggeration (the paper's objection: it must be
// redone whenever k changes), within 2^26 voxels (512 MB as RG32F): where the data's own cell
// size would need more, the voxels grow until it fits.
constexpr std::size_t kMaxBaselineVoxels = std::size_t(1) << 26;
constexpr int kWarmUpFrames = 2;

struct Resampled {
  volume::CartesianVolume volume;
  double scale = 1.0;
};

Result<Resampled> resampleBaseline(const volume::LoadedVolume& v, double k, double scale) {
  for (Resampled b{{}, scale};; b.scale *= 1.25) {
    auto resampled = volume::resampleCartesian(*v.steps.current, v.placement, k, b.scale,
                                               kMaxBaselineVoxels);
    if (resampled) {
      b.volume = std::move(resampled.value());
      return b;
    }
    if (b.scale > 64.0) return resampled.error();
  }
}

// What the viewer shows while the camera moves: the half-size frame scaled up to the window by
// the blit's bilinear filter (texel centres aligned, the stored sRGB bytes interpolated as
// they are), so that its error is measured against the full-size reference.
io::Image scaleUp(const io::Image& small, int width, int height) {
  io::Image out(width, height);
  const auto coordinate = [](int i, int to, int from, int& i0, int& i1, double& f) {
    const double s = std::clamp((i + 0.5) * double(from) / double(to) - 0.5, 0.0, double(from - 1));
    i0 = int(std::floor(s));
    i1 = std::min(i0 + 1, from - 1);
    f = s - double(i0);
  };
  for (int y = 0; y < height; ++y) {
    int y0, y1;
    double fy;
    coordinate(y, height, small.height, y0, y1, fy);
    for (int x = 0; x < width; ++x) {
      int x0, x1;
      double fx;
      coordinate(x, width, small.width, x0, x1, fx);
      for (int ch = 0; ch < 4; ++ch) {
        const double top = (1.0 - fx) * small.at(x0, y0)[ch] + fx * small.at(x1, y0)[ch];
        const double bottom = (1.0 - fx) * small.at(x0, y1)[ch] + fx * small.at(x1, y1)[ch];
        out.at(x, y)[ch] = std::uint8_t(std::lround((1.0 - fy) * top + fy * bottom));
      }
    }
  }
  return out;
}

// Draws @p frames frames after the warm-up ones; the GPU time of all passes per frame, and the
// median of each pass, go into @p m.
Status time(scene::Renderer& renderer, const geo::Camera& camera, const scene::FrameSettings& frame,
            int frames, Measurement& m) {
  std::vector<double> totals;
  std::vector<std::pair<std::string, std::vector<double>>> passes;
  for (int f = 0; f < frames + kWarmUpFrames; ++f) {
    if (auto s = renderer.render(camera, frame); !s) return s;
    const auto& measured = renderer.passTimes(true);
    if (passes.size() != measured.size()) {
      passes.clear();
      for (const auto& p : measured) passes.push_back({p.pass, {}});
    }
    double total = 0.0;
    for (std::size_t i = 0; i < measured.size(); ++i) {
      total += measured[i].milliseconds;
      if (f >= kWarmUpFrames) passes[i].second.push_back(measured[i].milliseconds);
    }
    if (f >= kWarmUpFrames) totals.push_back(total);
  }
  m.msMedian = median(totals);
  m.msMin = *std::min_element(totals.begin(), totals.end());
  m.msMax = *std::max_element(totals.begin(), totals.end());
  for (const auto& [pass, t] : passes)
    if (!t.empty()) m.passes.push_back({pass, median(t)});
  return Ok{};
}

// One run's state across views: the reference and texture caches, the baselines.
class Run {
 public:
  Run(scene::Renderer& renderer, const volume::LoadedVolume& v, const Protocol& p)
      : renderer_(renderer), volume_(v), protocol_(p) {}

  Status view(double k, double km, Results& out) {
    const geo::GeoExtent& extent = volume_.placement.extent;
    geo::LookAt look;
    look.longitudeRadians = extent.centerLongitudeRadians();
    look.latitudeRadians = extent.centerLatitudeRadians();
    look.rangeMeters = km * 1000.0;
    const geo::Camera camera = geo::Camera::fromLookAt(
        look, protocol_.widthPx, protocol_.heightPx, protocol_.verticalFovRadians, k);
    std::map<volume::TextureFormat, io::Image> references;  // this view's, per stored format
    for (const Configuration& c : protocol_.configurations) {
      if (!references.count(c.format)) references[c.format] = reference(camera, k, c.format);
      auto m = measure(c, camera, k, km, references.at(c.format), out);
      if (!m) return m.error();
      out.rows.push_back(std::move(m.value()));
    }
    return Ok{};
  }

 private:
  io::Image reference(const geo::Camera& camera, double k, volume::TextureFormat format) const {
    reference::ReferenceScene scene;
    scene.placement = volume_.placement;
    scene.steps = volume_.steps;
    scene.transfer = &volume_.transfer;
    scene.format = format;
    scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
    return reference::render(camera, scene, k);
  }

  // Uploads what @p c draws (the spherical texture in its format, or k's baseline) unless it
  // is there already; the baseline is made on first use.
  Result<const Resampled*> upload(const Configuration& c, double k, Results& out) {
    if (c.cartesian && !baselines_.count(k)) {
      auto b = resampleBaseline(volume_, k, c.setting);
      if (!b) return b.error();
      const auto& box = b->volume.box;
      out.baselines.push_back({k, box.nx, box.ny, box.nz, b->scale, b->volume.seconds});
      baselines_[k] = std::move(b.value());
    }
    const std::string key = c.cartesian ? fmt::format("cartesian k={}", k) : volume::toString(c.format);
    if (uploaded_ != key) {
      if (c.cartesian)
        renderer_.setVolume({baselines_.at(k).volume.volume, nullptr, 0.0},
                            volume::TextureFormat::R32F, false);
      else
        renderer_.setVolume(volume_.steps, c.format, volume_.placement.extent.isGlobal());
      uploaded_ = key;
    }
    return c.cartesian ? &baselines_.at(k) : nullptr;
  }

  Result<Measurement> measure(const Configuration& c, const geo::Camera& camera, double k,
                              double km, const io::Image& reference, Results& out) {
    auto baseline = upload(c, k, out);
    if (!baseline) return baseline.error();
    scene::FrameSettings frame;
    frame.layers = scene::Layers::parse("volume").value();
    frame.exaggeration = k;
    frame.placement = volume_.placement;
    frame.rayCast = c.rayCast();
    if (c.cartesian) frame.cartesian = baseline.value()->volume.box;
    const int w = protocol_.widthPx, h = protocol_.heightPx;
    const geo::Camera drawn =
        c.half ? camera.resized(std::max(w / 2, 1), std::max(h / 2, 1)) : camera;
    Measurement m;
    m.config = c;
    m.setting = c.cartesian ? baseline.value()->scale : c.setting;
    m.distanceKm = km;
    m.exaggeration = k;
    m.widthPx = w;
    m.heightPx = h;
    if (auto s = time(renderer_, drawn, frame, protocol_.frames, m); !s) return s.error();
    const io::Image image = c.half ? scaleUp(renderer_.readOutput(), w, h) : renderer_.readOutput();
    const auto samples = renderer_.volumeSampleStats();
    m.coveredPixels = samples.coveredPixels;
    m.samplesPerPixel = samples.meanSamples;
    auto error = reference::compare(image, reference);
    if (!error) return error.error();
    m.error = error.value();
    return m;
  }

  scene::Renderer& renderer_;
  const volume::LoadedVolume& volume_;
  const Protocol& protocol_;
  std::map<double, Resampled> baselines_;
  std::string uploaded_;  // what the volume texture holds now
};

}  // namespace

Protocol defaultProtocol(bool quick) {
  Protocol p;
  for (const std::string& label : protocolLabels(quick))
    p.configurations.push_back(parseConfiguration(label).value());
  if (quick) {
    p.distancesKm = {17832.0, 2000.0};
    p.exaggerations = {1.0, 20.0};
    p.frames = 3;
  } else {
    for (int i = 0; i < 13; ++i) p.distancesKm.push_back(17832.0 - i * (17832.0 - 2000.0) / 12.0);
    p.exaggerations = {1.0, 5.0, 10.0, 15.0, 20.0, 25.0};
    p.frames = 10;
  }
  p.verticalFovRadians = geo::radians(45.0);
  return p;
}

Result<Results> run(gl::Device& device, scene::Renderer& renderer,
                    const volume::LoadedVolume& volume, const Protocol& protocol,
                    const Progress& progress) {
  Results out;
  out.distancesKm = protocol.distancesKm;
  out.exaggerations = protocol.exaggerations;
  out.frames = protocol.frames;
  out.renderer = device.info().renderer;
  out.version = device.info().version;
  out.variable = volume.variable;
  out.timeLabel = volume.timeLabel;
  out.nx = volume.placement.nx;
  out.ny = volume.placement.ny;
  out.nz = volume.placement.nz;
  renderer.setTransferFunction(volume.transfer);
  Run state(renderer, volume, protocol);
  const std::size_t views = protocol.distancesKm.size() * protocol.exaggerations.size();
  std::size_t view = 0;
  for (double k : protocol.exaggerations)
    for (double km : protocol.distancesKm) {
      if (auto s = state.view(k, km, out); !s) return s.error();
      if (progress) progress(++view, views, k, km);
    }
  return out;
}

}  // namespace atmo::bench
