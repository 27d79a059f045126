#include "atmoglobe/bench/runner.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/scene/moving.hpp"
#include "atmoglobe/volume/cartesian.hpp"
#include "measuring.hpp"

namespace atmo::bench {

namespace {

// The Cartesian baseline is resampled once per exaggeration (the paper's objection: it must be
// redone whenever k changes), within 2^26 voxels (512 MB as RG32F): where the data's own cell
// size would need more, the voxels grow until it fits.
constexpr std::size_t kMaxBaselineVoxels = std::size_t(1) << 26;

struct Resampled {
  volume::CartesianVolume volume;
  double scale = 1.0;
};

Result<Resampled> resampleBaseline(const volume::LoadedVolume& v, double k, double scale) {
  for (Resampled b{{}, scale};; b.scale *= 1.25) {
    auto resampled =
        volume::resampleCartesian(*v.steps.current, v.placement, k, b.scale, kMaxBaselineVoxels);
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

// The reference of a view and what it is compared with.
struct ViewReference {
  io::Image picture, background;
};

reference::ReferenceScene referenceScene(const Workload& w, volume::TextureFormat format) {
  return comparisonScene(w.truth ? *w.truth : *w.volume, w.transfer, format);
}

// One run's state across views: the reference and texture caches, the baselines.
class Run {
 public:
  Run(scene::Renderer& renderer, const Protocol& p) : renderer_(renderer), protocol_(p) {}

  void begin(const Workload& w) {
    renderer_.setTransferFunction(w.transfer);
    workload_ = &w;
  }

  // Every configuration at @p v; with @p convergence also the reference's own error there.
  Status view(const View& v, std::size_t index, bool convergence, Results& out) {
    const geo::Camera camera = cameraOf(v);
    // Per stored format and isosurfaces drawn (none, with the volume, alone).
    std::map<std::pair<volume::TextureFormat, int>, ViewReference> references;
    const auto referenceFor = [&](volume::TextureFormat format,
                                  const volume::IsoSettings& iso) -> const ViewReference& {
      const auto key = std::pair{format, iso.empty() ? 0 : iso.showVolume ? 1 : 2};
      if (!references.count(key)) {
        reference::ReferenceScene scene = referenceScene(*workload_, format);
        scene.iso = iso;
        reference::ReferenceOptions options;
        options.stepVoxels = workload_->referenceStepVoxels;
        references[key] = {reference::render(camera, scene, v.exaggeration, options),
                           reference::renderBackground(camera, scene)};
      }
      return references.at(key);
    };
    const auto referenceIn = [&](volume::TextureFormat format) -> const ViewReference& {
      return referenceFor(format, {});
    };
    for (const Configuration& c : workload_->configurations) {
      auto m = measure(c, v, index, camera,
                       referenceFor(c.format, c.rayCast(workload_->iso).iso), out);
      if (!m) return m.error();
      out.rows.push_back(std::move(m.value()));
    }
    if (convergence) {
      // The picture every configuration was compared with (1/8 voxel unless the workload
      // says), against a quarter of its step.
      const volume::TextureFormat format = workload_->volume->format;
      const ViewReference& coarse = referenceIn(format);
      reference::ReferenceOptions fine;
      fine.stepVoxels = 0.25 * workload_->referenceStepVoxels;
      const io::Image finer =
          reference::render(camera, referenceScene(*workload_, format), v.exaggeration, fine);
      out.convergence.push_back(
          {workload_->name, v.name, v.exaggeration,
           reference::compare(coarse.picture, finer, &coarse.background).value()});
    }
    return Ok{};
  }

 private:
  geo::Camera cameraOf(const View& v) const {
    return geo::Camera::fromLookAt(v.look, protocol_.widthPx, protocol_.heightPx,
                                   protocol_.verticalFovRadians, v.exaggeration);
  }

  // Uploads what @p c draws (the spherical texture in its format, or k's baseline) unless it
  // is there already; the baseline is made on first use.
  Result<const Resampled*> upload(const Configuration& c, double k, Results& out) {
    const std::string baselineKey = fmt::format("{} k={}", workload_->field, k);
    if (c.cartesian && !baselines_.count(baselineKey)) {
      auto b = resampleBaseline(*workload_->volume, k, c.setting);
      if (!b) return b.error();
      const auto& box = b->volume.box;
      out.baselines.push_back(
          {workload_->name, k, box.nx, box.ny, box.nz, b->scale, b->volume.seconds});
      baselines_[baselineKey] = std::move(b.value());
    }
    const std::string key = c.cartesian ? "cartesian " + baselineKey
                                        : workload_->field + " " + volume::toString(c.format);
    if (uploaded_ != key) {
      if (c.cartesian)
        renderer_.setVolume({baselines_.at(baselineKey).volume.volume, nullptr, 0.0},
                            volume::TextureFormat::R32F, false);
      else
        renderer_.setVolume(workload_->volume->steps, c.format,
                            workload_->volume->placement.wraps());
      uploaded_ = key;
    }
    return c.cartesian ? &baselines_.at(baselineKey) : nullptr;
  }

  Result<Measurement> measure(const Configuration& c, const View& v, std::size_t index,
                              const geo::Camera& camera, const ViewReference& reference,
                              Results& out) {
    const double k = v.exaggeration;
    auto baseline = upload(c, k, out);
    if (!baseline) return baseline.error();
    scene::FrameSettings frame = volumeFrame(workload_->volume->placement, k, c.rayCast(workload_->iso));
    frame.volumeReduction = c.reduction;
    if (c.moving) frame = scene::whileMoving(frame, {c.reduction});
    if (c.cartesian) frame.cartesian = baseline.value()->volume.box;
    const int w = protocol_.widthPx, h = protocol_.heightPx;
    const geo::Camera drawn =
        c.half ? camera.resized(std::max(w / 2, 1), std::max(h / 2, 1)) : camera;
    Measurement m;
    m.config = c;
    m.workload = workload_->name;
    m.suite = workload_->suite;
    m.view = v.name;
    m.viewIndex = index;
    m.setting = c.cartesian ? baseline.value()->scale : c.setting;
    m.distanceKm = v.look.rangeMeters / 1000.0;
    m.exaggeration = k;
    m.headingDeg = geo::degrees(v.look.headingRadians);
    m.pitchDeg = geo::degrees(v.look.pitchRadians);
    m.widthPx = w;
    m.heightPx = h;
    auto times = timeFrames(renderer_, drawn, frame, protocol_.frames);
    if (!times) return times.error();
    m.msMedian = times->gpuMedian;
    m.msMin = times->gpuMin;
    m.msMax = times->gpuMax;
    m.passes = std::move(times->passes);
    const io::Image image = c.half ? scaleUp(renderer_.readOutput(), w, h) : renderer_.readOutput();
    const auto samples = renderer_.volumeSampleStats();
    m.coveredPixels = samples.coveredPixels;
    m.samplesPerPixel = samples.meanSamples;
    auto error = reference::compare(image, reference.picture, &reference.background);
    if (!error) return error.error();
    m.error = error.value();
    return m;
  }

  scene::Renderer& renderer_;
  const Protocol& protocol_;
  const Workload* workload_ = nullptr;
  std::map<std::string, Resampled> baselines_;  // by field and k
  std::string uploaded_;                        // what the volume texture holds now
};

geo::LookAt lookAtCentre(const volume::VolumePlacement& p) {
  geo::LookAt look;
  const geo::Cartographic centre = volume::geographicAt(p, 0.5, 0.5, 0.0);
  look.longitudeRadians = centre.longitudeRadians;
  look.latitudeRadians = centre.latitudeRadians;
  return look;
}

}  // namespace

std::vector<double> fig13Distances(bool quick) {
  if (quick) return {17832.0, 2000.0};
  std::vector<double> d;
  for (int i = 0; i < 13; ++i) d.push_back(17832.0 - i * (17832.0 - 2000.0) / 12.0);
  return d;
}

std::vector<double> fig13Exaggerations(bool quick) {
  if (quick) return {1.0, 20.0};
  return {1.0, 5.0, 10.0, 15.0, 20.0, 25.0};
}

std::vector<View> fig13Views(const volume::VolumePlacement& placement,
                             const std::vector<double>& distancesKm,
                             const std::vector<double>& exaggerations) {
  std::vector<View> views;
  for (double k : exaggerations)
    for (double km : distancesKm) {
      View v{fmt::format("{:.0f} km", km), lookAtCentre(placement), k};
      v.look.rangeMeters = km * 1000.0;
      views.push_back(v);
    }
  return views;
}

std::vector<double> explorationExaggerations(bool quick) {
  if (quick) return {20.0};
  return {1.0, 5.0, 20.0};
}

std::vector<View> explorationViews(const volume::VolumePlacement& placement,
                                   const std::vector<double>& exaggerations, bool quick) {
  // Oblique views as users fly them: range km, heading and pitch in degrees.
  struct Oblique {
    double km, heading, pitch;
  };
  const std::vector<Oblique> oblique = quick ? std::vector<Oblique>{{1200.0, -20.0, -50.0}}
                                             : std::vector<Oblique>{{1200.0, -20.0, -50.0},
                                                                    {3000.0, 30.0, -35.0},
                                                                    {600.0, 200.0, -25.0},
                                                                    {300.0, 90.0, -60.0}};
  const double depth = placement.topMeters - placement.bottomMeters;
  std::vector<View> views;
  for (double k : exaggerations) {
    for (const Oblique& o : oblique) {
      View v{fmt::format("oblique {:.0f} km", o.km), lookAtCentre(placement), k};
      v.look.rangeMeters = o.km * 1000.0;
      v.look.headingRadians = geo::radians(o.heading);
      v.look.pitchRadians = geo::radians(o.pitch);
      views.push_back(v);
    }
    if (quick) continue;
    // From inside: the camera at three quarters of the data's height, looking 5° down across
    // the storm (long rays through the volume, the camera's own shell crossings).
    View inside{"inside", lookAtCentre(placement), k};
    inside.look.targetHeightMeters = placement.bottomMeters + 0.5 * depth;
    inside.look.pitchRadians = geo::radians(-5.0);
    inside.look.rangeMeters = 0.25 * depth * k / std::sin(geo::radians(5.0));
    views.push_back(inside);
    // Grazing the top: rays meet the top shell at 3°, from 800 km.
    View grazing{"grazing top", lookAtCentre(placement), k};
    grazing.look.targetHeightMeters = placement.topMeters;
    grazing.look.headingRadians = geo::radians(45.0);
    grazing.look.pitchRadians = geo::radians(-3.0);
    grazing.look.rangeMeters = 800.0e3;
    views.push_back(grazing);
  }
  return views;
}

std::vector<double> stabilityExaggerations() { return {1.0, 5.0, 20.0, 50.0, 100.0, 300.0, 1000.0}; }

std::vector<View> stabilityViews(const volume::VolumePlacement& placement,
                                 const std::vector<double>& exaggerations) {
  const double top = placement.topMeters, bottom = placement.bottomMeters;
  std::vector<View> views;
  for (double k : exaggerations) {
    const double outer = geo::kEarthRadiusMeters + top * k;  // the top shell's radius
    // The whole shell in a 45° view from twice its radius.
    const double far = 2.0 * outer - geo::kEarthRadiusMeters;
    auto view = [&](const char* name, geo::LookAt look, double rangeM, double headingDeg,
                    double pitchDeg, double heightM) {
      look.rangeMeters = rangeM;
      look.headingRadians = geo::radians(headingDeg);
      look.pitchRadians = geo::radians(pitchDeg);
      look.targetHeightMeters = heightM;
      views.push_back({name, look, k});
    };
    geo::LookAt pole, overPole;
    pole.latitudeRadians = 0.5 * geo::kPi;
    overPole.longitudeRadians = geo::radians(30.0);
    overPole.latitudeRadians = geo::radians(80.0);
    view("centre", lookAtCentre(placement), far, 0, -90, 0);
    view("pole", pole, far, 0, -90, 0);
    view("oblique over the pole", overPole, outer, 0, -45, 0);
    // Level, just under the top shell: the middle rows of rays run along it.
    view("grazing the top", lookAtCentre(placement), 500e3, 90, 0, top - 0.01 * (top - bottom));
    view("inside", lookAtCentre(placement), 50e3, 45, 0, 0.5 * (top + bottom));
  }
  return views;
}

Result<volume::TransferFunction> workloadTransfer(const std::string& name,
                                                  const volume::TransferFunction& like) {
  using TF = volume::TransferFunction;
  const double lo = like.minValue(), hi = like.maxValue();
  if (name == "default") return like;
  if (name == "sharp")
    // Two bands 4 % of the range wide, 0.9 per voxel at their peaks: thin shells of a few
    // cells where a sampler that steps over a cell misses or doubles a band.
    return TF::fromStops(*TF::colormap("viridis"),
                         {{0.0, 0.0},
                          {0.18, 0.0},
                          {0.20, 0.9},
                          {0.22, 0.0},
                          {0.48, 0.0},
                          {0.50, 0.9},
                          {0.52, 0.0},
                          {1.0, 0.0}},
                         lo, hi);
  if (name == "opaque")
    // A step from nothing to near-opaque across 2 % of the range: close to an isosurface at
    // 30 % of the range, where the ray first crosses it is all that shows.
    return TF::fromStops(*TF::colormap("magma"),
                         {{0.0, 0.0}, {0.29, 0.0}, {0.31, 0.95}, {1.0, 0.95}}, lo, hi);
  if (name == "strong")
    return TF::fromStops(*TF::colormap("viridis"), {{0.0, 0.0}, {0.08, 0.0}, {0.5, 0.12}, {1.0, 0.25}},
                         lo, hi);
  return makeUsageError("transfer function '" + name +
                        "': expected default, sharp, opaque or strong");
}

std::vector<std::string> explorationLabels(bool quick) {
  if (quick) return {"paper/128", "adaptive/0.5"};
  return {"paper/32",
          "paper/64",
          "paper/128",
          "paper/256",
          "paper/512",
          "paper/1024",
          "adaptive/0.125",
          "adaptive/0.25",
          "adaptive/0.5",
          "adaptive/1",
          "adaptive/2",
          "adaptive/0.5/no-preint",
          "adaptive/0.5/no-skip",
          "adaptive/0.5/r16f",
          "adaptive/0.5/r8",
          "adaptive/0.5/half",
          "moving"};
}

std::vector<volume::IsoSurface> workloadIso(const std::string& variable,
                                            const volume::TransferFunction& like) {
  const bool condensate = variable.size() >= 2 && variable[0] == 'Q' &&
                          (variable == "QCLOUD" || variable == "QICE" || variable == "QRAIN" ||
                           variable == "QSNOW" || variable == "QGRAUP");
  const double value = condensate ? 1e-4 : 0.5 * (like.minValue() + like.maxValue());
  return {{value, glm::dvec3(0.9), 0.6}};
}

std::vector<std::string> isoLabels(bool quick) {
  if (quick) return {"adaptive/0.5", "adaptive/0.5/iso", "adaptive/0.5/iso-only"};
  return {"adaptive/0.5", "adaptive/0.5/iso", "adaptive/2/iso", "adaptive/0.5/iso-only",
          "adaptive/2/iso-only"};
}

Result<Results> run(gl::Device& device, scene::Renderer& renderer, const Protocol& protocol,
                    const Progress& progress) {
  Results out;
  out.frames = protocol.frames;
  out.renderer = device.info().renderer;
  out.version = device.info().version;
  Run state(renderer, protocol);
  std::size_t views = 0, view = 0;
  for (const Workload& w : protocol.workloads) views += w.views.size();
  for (const Workload& w : protocol.workloads) {
    const auto& p = w.volume->placement;
    out.workloads.push_back(
        {w.name, w.suite, w.field, w.transferName, w.views.size(), p.nx, p.ny, p.nz});
    state.begin(w);
    // The reference's own error is taken at the workload's middle view.
    for (std::size_t i = 0; i < w.views.size(); ++i) {
      const bool convergence = protocol.referenceConvergence && i == w.views.size() / 2;
      if (auto s = state.view(w.views[i], view, convergence, out); !s) return s.error();
      if (progress) progress(++view, views, w, w.views[i]);
    }
  }
  return out;
}

}  // namespace atmo::bench
