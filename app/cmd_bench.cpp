// atmoglobe bench: the paper's performance experiment (its Fig. 13) with the error axis it
// lacks. Every configuration runs side by side in one process on the same GL device, and every
// time comes with its error against the CPU reference of the same view.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/gl/headless_context.hpp"
#include "atmoglobe/io/atomic_file.hpp"
#include "atmoglobe/reference/reference_renderer.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "atmoglobe/volume/cartesian.hpp"
#include "commands.hpp"

namespace atmo::app {

namespace {

struct Config {
  volume::Method method;
  double setting;  // samples (paper), step in voxels (adaptive), voxel scale (Cartesian)
  volume::TextureFormat format;
  bool skipping;
  bool cartesian = false;
  bool preintegrated = true;
  bool half = false;  // the viewer's frame while the camera moves: half size, scaled up
  bool visibleBounds = true;  // false: entry and exit from the whole volume's mesh
  bool earlyStop = true;      // adaptive: early ray termination
  std::string label() const {
    if (cartesian) return fmt::format("cartesian/{}", setting);
    return method == volume::Method::Paper
               ? fmt::format("paper/{}", int(setting))
               : fmt::format("adaptive/{}{}{}{}{}{}{}", setting,
                             format == volume::TextureFormat::R32F
                                 ? ""
                                 : std::string("/") + volume::toString(format),
                             skipping ? "" : "/no-skip", preintegrated ? "" : "/no-preint",
                             visibleBounds ? "" : "/whole-mesh", earlyStop ? "" : "/no-early-stop",
                             half ? "/half" : "");
  }
};

// results.csv's method column: paper, adaptive (with -noskip, -nopreint, -wholemesh,
// -noearlystop, -half where those apply) or cartesian.
std::string methodColumn(const Config& c) {
  if (c.cartesian) return "cartesian";
  if (c.method == volume::Method::Paper) return "paper";
  return std::string("adaptive") + (c.skipping ? "" : "-noskip") +
         (c.preintegrated ? "" : "-nopreint") + (c.visibleBounds ? "" : "-wholemesh") +
         (c.earlyStop ? "" : "-noearlystop") + (c.half ? "-half" : "");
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

// A configuration from its label: paper/N, cartesian/SCALE or
// adaptive/STEP[/r16f|/r8][/no-skip][/no-preint][/whole-mesh][/no-early-stop][/half].
Result<Config> parseConfig(const std::string& label) {
  std::vector<std::string> parts;
  for (std::size_t from = 0;;) {
    const std::size_t slash = label.find('/', from);
    parts.push_back(label.substr(from, slash - from));
    if (slash == std::string::npos) break;
    from = slash + 1;
  }
  const auto bad = [&](const std::string& why) {
    return makeError(fmt::format("configuration '{}': {} (expected paper/N, "
                                 "adaptive/STEP[/r16f|/r8][/no-skip][/no-preint][/whole-mesh]"
                                 "[/no-early-stop][/half] or cartesian/SCALE)",
                                 label, why));
  };
  if (parts.size() < 2) return bad("no setting");
  double setting = 0.0;
  try {
    std::size_t used = 0;
    setting = std::stod(parts[1], &used);
    if (used != parts[1].size()) return bad("setting '" + parts[1] + "' is not a number");
  } catch (const std::exception&) {
    return bad("setting '" + parts[1] + "' is not a number");
  }
  Config c{volume::Method::Adaptive, setting, volume::TextureFormat::R32F, true};
  if (parts[0] == "paper") {
    if (parts.size() != 2 || setting < 1 || setting > 4096 || setting != std::floor(setting))
      return bad("paper takes a whole number of samples, 1..4096");
    c.method = volume::Method::Paper;
    c.skipping = false;
  } else if (parts[0] == "cartesian") {
    if (parts.size() != 2 || !(setting >= 0.25 && setting <= 16.0))
      return bad("cartesian takes a voxel scale, 0.25..16");
    c.cartesian = true;
    c.skipping = false;
  } else if (parts[0] == "adaptive") {
    if (!(setting >= 0.01 && setting <= 8.0)) return bad("adaptive takes a step of 0.01..8 voxels");
    for (std::size_t i = 2; i < parts.size(); ++i) {
      if (parts[i] == "no-skip") {
        c.skipping = false;
      } else if (parts[i] == "no-preint") {
        c.preintegrated = false;
      } else if (parts[i] == "whole-mesh") {
        c.visibleBounds = false;
      } else if (parts[i] == "no-early-stop") {
        c.earlyStop = false;
      } else if (parts[i] == "half") {
        c.half = true;
      } else if (auto f = volume::parseTextureFormat(parts[i]); f) {
        c.format = f.value();
      } else {
        return bad("unknown option '" + parts[i] + "'");
      }
    }
  } else {
    return bad("unknown method '" + parts[0] + "'");
  }
  return c;
}

struct Row {
  Config config;
  double distanceKm, exaggeration;
  int width, height;
  double msMedian, msMin, msMax;
  std::size_t covered;
  double samplesPerPixel;
  reference::ImageError error;
  std::vector<std::pair<std::string, double>> passes;  // median GPU ms per pass
};

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::string csvNumber(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "inf"; }

}  // namespace

int runBench(const BenchCommand& cmd) {
  auto sizeText = ViewOptionsText{};
  sizeText.size = cmd.size;
  sizeText.layers = "volume";
  sizeText.volume = cmd.volume;
  auto options = validate(sizeText);
  if (!options) {
    printError("bench", options.error().message);
    return kExitUsage;
  }
  using volume::Method;
  using volume::TextureFormat;
  // Quick: paper/128, the default and the Cartesian baseline; --only: what it names.
  std::vector<std::string> labels = {"paper/128", "adaptive/0.5", "cartesian/1"};
  if (!cmd.quick)
    labels = {"paper/64",     "paper/128",       "adaptive/0.5",         "cartesian/1",
              "paper/256",    "adaptive/0.25",   "adaptive/1",           "adaptive/0.5/no-skip",
              "adaptive/0.5/no-preint",          "adaptive/0.5/r16f",    "adaptive/0.5/r8",
              "adaptive/0.5/half"};
  if (!cmd.only.empty()) labels = cmd.only;
  std::vector<Config> configs;
  for (const std::string& label : labels) {
    auto c = parseConfig(label);
    if (!c) {
      printError("bench", "--only: " + c.error().message);
      return kExitUsage;
    }
    configs.push_back(c.value());
  }
  std::error_code ec;
  std::filesystem::create_directories(cmd.out, ec);
  if (ec || !std::filesystem::is_directory(cmd.out)) {
    printError("bench", fmt::format("--out {}: cannot create folder", cmd.out));
    return kExitFailure;
  }
  sizeText.data = cmd.data;
  if (auto s = openData(sizeText.globe, *options); !s) {
    printError("bench", s.error().message);
    return kExitFailure;
  }
  const volume::LoadedVolume& loaded = *options->loaded;
  auto context = gl::HeadlessContext::create(false);
  if (!context) {
    printError("bench", context.error().message);
    return kExitFailure;
  }
  gl::Device& device = context.value()->device();
  auto renderer =
      scene::Renderer::create(device, gl::ShaderLibrary(gl::ShaderLibrary::defaultRoot()));
  if (!renderer) {
    printError("bench", renderer.error().message);
    return kExitFailure;
  }
  renderer.value()->setTransferFunction(loaded.transfer);

  // The paper's protocol: 13 distances evenly from 17 832 km to 2 000 km, k = 1 … 25.
  std::vector<double> distances, ks;
  if (cmd.quick) {
    distances = {17832.0, 2000.0};
    ks = {1.0, 20.0};
  } else {
    for (int i = 0; i < 13; ++i) distances.push_back(17832.0 - i * (17832.0 - 2000.0) / 12.0);
    ks = {1.0, 5.0, 10.0, 15.0, 20.0, 25.0};
  }
  if (!cmd.distancesKm.empty()) distances = cmd.distancesKm;
  if (!cmd.exaggerations.empty()) ks = cmd.exaggerations;
  const int frames = cmd.quick ? 3 : 10;
  const int w = options->widthPx, h = options->heightPx;
  const geo::GeoExtent& extent = loaded.placement.extent;
  std::vector<Row> rows;
  const std::size_t views = distances.size() * ks.size();
  std::size_t view = 0;
  std::string uploaded;  // what the volume texture holds now
  // The Cartesian baseline, resampled once per exaggeration (the paper's objection: it must be
  // redone whenever k changes), within a memory budget of 2^26 voxels (512 MB as RG32F): where
  // the data's own cell size would need more, the voxels grow until it fits.
  struct Baseline {
    volume::CartesianVolume volume;
    double scale = 1.0;
  };
  std::map<double, Baseline> baselines;
  constexpr std::size_t kMaxBaselineVoxels = std::size_t(1) << 26;
  const auto start = std::chrono::steady_clock::now();
  for (double k : ks) {
    for (double d : distances) {
      ++view;
      geo::LookAt look;
      look.longitudeRadians = extent.centerLongitudeRadians();
      look.latitudeRadians = extent.centerLatitudeRadians();
      look.rangeMeters = d * 1000.0;
      const geo::Camera camera = geo::Camera::fromLookAt(look, w, h, geo::radians(kFovYDegrees), k);
      reference::ReferenceScene scene;
      scene.placement = loaded.placement;
      scene.steps = loaded.steps;
      scene.transfer = &loaded.transfer;
      scene.sphereLinear = glm::dvec3(scene::kComparisonSphereLinear[0]);
      std::map<TextureFormat, io::Image> refs;
      for (const Config& c : configs) {
        if (!refs.count(c.format)) {
          scene.format = c.format;
          refs[c.format] = reference::render(camera, scene, k);
        }
        const std::string key =
            c.cartesian ? fmt::format("cartesian k={}", k) : volume::toString(c.format);
        if (c.cartesian && !baselines.count(k)) {
          Baseline b;
          b.scale = c.setting;
          for (;;) {
            auto resampled = volume::resampleCartesian(*loaded.steps.current, loaded.placement, k, b.scale,
                                                       kMaxBaselineVoxels);
            if (resampled) {
              b.volume = std::move(resampled.value());
              break;
            }
            if (b.scale > 64.0) {
              printError("bench", resampled.error().message);
              return kExitFailure;
            }
            b.scale *= 1.25;
          }
          baselines[k] = std::move(b);
        }
        if (uploaded != key) {
          if (c.cartesian)
            renderer.value()->setVolume({baselines.at(k).volume.volume, nullptr, 0.0},
                                        TextureFormat::R32F, false);
          else
            renderer.value()->setVolume(loaded.steps, c.format, extent.isGlobal());
          uploaded = key;
        }
        scene::FrameSettings frame;
        frame.layers = scene::Layers::parse("volume").value();
        frame.exaggeration = k;
        frame.placement = loaded.placement;
        frame.rayCast.method = c.method;
        frame.rayCast.samples = int(c.setting);
        frame.rayCast.stepVoxels = c.setting;
        frame.rayCast.emptySpaceSkipping = c.skipping;
        frame.rayCast.preintegrated = c.preintegrated;
        frame.rayCast.visibleBounds = c.visibleBounds;
        frame.rayCast.earlyTermination = c.method == Method::Adaptive && c.earlyStop;
        if (c.cartesian) {
          frame.cartesian = baselines.at(k).volume.box;
          frame.rayCast.stepVoxels = 0.5;  // half the smallest voxel side
        }
        std::vector<double> times;
        std::vector<std::pair<std::string, std::vector<double>>> passTimes;
        const geo::Camera drawn =
            c.half ? camera.resized(std::max(w / 2, 1), std::max(h / 2, 1)) : camera;
        for (int f = 0; f < frames + 2; ++f) {  // two warm-up frames
          if (auto s = renderer.value()->render(drawn, frame); !s) {
            printError("bench", s.error().message);
            return kExitFailure;
          }
          double total = 0.0;
          const auto& measured = renderer.value()->passTimes(true);
          if (passTimes.size() != measured.size()) {
            passTimes.clear();
            for (const auto& p : measured) passTimes.push_back({p.pass, {}});
          }
          for (std::size_t i = 0; i < measured.size(); ++i) {
            total += measured[i].milliseconds;
            if (f >= 2) passTimes[i].second.push_back(measured[i].milliseconds);
          }
          if (f >= 2) times.push_back(total);
        }
        std::vector<std::pair<std::string, double>> passMedians;
        for (const auto& [pass, t] : passTimes)
          if (!t.empty()) passMedians.push_back({pass, median(t)});
        const io::Image image = c.half ? scaleUp(renderer.value()->readOutput(), w, h)
                                       : renderer.value()->readOutput();
        const auto samples = renderer.value()->volumeSampleStats();
        Row r{c,
              d,
              k,
              w,
              h,
              median(times),
              *std::min_element(times.begin(), times.end()),
              *std::max_element(times.begin(), times.end()),
              samples.coveredPixels,
              samples.meanSamples,
              reference::compare(image, refs[c.format]).value(),
              passMedians};
        rows.push_back(r);
      }
      std::fprintf(stderr, "bench [%zu/%zu] k=%g distance %.0f km\n", view, views, k, d);
    }
  }

  // results.csv
  std::string csv =
      "method,setting,format,distance_km,vscale,width,height,gpu_ms_median,gpu_ms_min,"
      "gpu_ms_max,covered_pixels,samples_per_pixel,rmse,max_err,psnr,renderer\n";
  std::string rendererName = device.info().renderer;
  std::replace(rendererName.begin(), rendererName.end(), ',', ';');
  for (const Row& r : rows)
    csv += fmt::format(
        "{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
        methodColumn(r.config),
        csvNumber(r.config.cartesian ? baselines.at(r.exaggeration).scale : r.config.setting),
        volume::toString(r.config.format), csvNumber(r.distanceKm),
        csvNumber(r.exaggeration), r.width, r.height, csvNumber(r.msMedian), csvNumber(r.msMin),
        csvNumber(r.msMax), r.covered, csvNumber(r.samplesPerPixel), csvNumber(r.error.rmse),
        csvNumber(r.error.maxError), csvNumber(r.error.psnr), rendererName);
  const std::filesystem::path out(cmd.out);
  if (auto s = io::writeFileAtomic(out / "results.csv", csv); !s) {
    printError("bench", s.error().message);
    return kExitFailure;
  }
  // passes.csv: where each frame's time goes (the median per pass), so a ratio of frame times
  // can be read against the fixed cost of the passes every method shares.
  std::string passesCsv = "configuration,distance_km,vscale,pass,gpu_ms_median\n";
  for (const Row& r : rows)
    for (const auto& [pass, ms] : r.passes)
      passesCsv += fmt::format("{},{},{},{},{}\n", r.config.label(), csvNumber(r.distanceKm),
                               csvNumber(r.exaggeration), pass, csvNumber(ms));
  if (auto s = io::writeFileAtomic(out / "passes.csv", passesCsv); !s) {
    printError("bench", s.error().message);
    return kExitFailure;
  }

  // summary.md: adaptive (default) against paper/128 per view.
  auto find = [&](const std::string& label, double d, double k) -> const Row* {
    for (const Row& r : rows)
      if (r.config.label() == label && r.distanceKm == d && r.exaggeration == k) return &r;
    return nullptr;
  };
  std::string md = fmt::format(
      "# Benchmark summary\n\nRenderer: {} ({}). Image {}x{}, data {} {} ({}x{}x{}), {} frames per "
      "measurement after 2 warm-up frames. Time is the GPU time of all passes from timer "
      "queries; error is against the CPU double-precision reference at the same size, in 8-bit "
      "units.\n\n| k | distance km | paper/128 ms | adaptive/0.5 ms | time ratio (paper/adaptive) "
      "| "
      "paper RMSE | adaptive RMSE | error ratio (adaptive/paper) "
      "|\n|---|---|---|---|---|---|---|---|\n",
      device.info().renderer, device.info().version, w, h, loaded.variable, loaded.timeLabel,
      loaded.placement.nx, loaded.placement.ny, loaded.placement.nz, frames);
  std::vector<double> timeRatios, errorRatios;
  int slower = 0;
  for (double k : ks)
    for (double d : distances) {
      const Row* p = find("paper/128", d, k);
      const Row* a = find("adaptive/0.5", d, k);
      if (!p || !a) continue;
      const double tr = p->msMedian / std::max(a->msMedian, 1e-9);
      // An error ratio means something only when both errors are measurable (above 0.01).
      const bool measurable = p->error.rmse > 0.01 && a->error.rmse > 0.01;
      const double er = a->error.rmse / std::max(p->error.rmse, 1e-12);
      timeRatios.push_back(tr);
      if (measurable) errorRatios.push_back(er);
      slower += tr < 1.0;
      md += fmt::format("| {} | {:.0f} | {:.2f} | {:.2f} | {:.2f} | {:.3f} | {:.3f} | {} |\n", k, d,
                        p->msMedian, a->msMedian, tr, p->error.rmse, a->error.rmse,
                        measurable ? fmt::format("{:.2f}", er) : std::string("—"));
    }
  md += fmt::format(
      "\nMedian time ratio (paper/128 ÷ adaptive/0.5): {:.2f}; median error ratio "
      "(adaptive ÷ paper): {:.2f}; views where adaptive is slower: {} of {}.\n",
      timeRatios.empty() ? 0.0 : median(timeRatios),
      errorRatios.empty() ? 0.0 : median(errorRatios), slower, timeRatios.size());
  md +=
      "\n## Every configuration (median over views)\n\n| configuration | GPU ms | RMSE | max err | "
      "samples/pixel | Pareto |\n|---|---|---|---|---|---|\n";
  // Medians per configuration, then the Pareto front: no other configuration is at least as
  // fast and at least as accurate, and better in one.
  struct Summary {
    std::string label;
    double ms, rmse, maxErr, spp;
  };
  std::vector<Summary> summaries;
  for (const Config& c : configs) {
    std::vector<double> t, e, m, sp;
    for (const Row& r : rows)
      if (r.config.label() == c.label()) {
        t.push_back(r.msMedian);
        e.push_back(r.error.rmse);
        m.push_back(r.error.maxError);
        sp.push_back(r.samplesPerPixel);
      }
    summaries.push_back({c.label(), median(t), median(e), median(m), median(sp)});
  }
  auto dominated = [&](const Summary& a) {
    return std::any_of(summaries.begin(), summaries.end(), [&](const Summary& b) {
      return b.ms <= a.ms && b.rmse <= a.rmse && (b.ms < a.ms || b.rmse < a.rmse);
    });
  };
  std::string pareto = "configuration,gpu_ms_median,rmse_median,on_front\n";
  for (const Summary& sm : summaries) {
    const bool front = !dominated(sm);
    md += fmt::format("| {} | {:.2f} | {:.3f} | {:.0f} | {:.1f} | {} |\n", sm.label, sm.ms,
                      sm.rmse, sm.maxErr, sm.spp, front ? "on the front" : "");
    pareto += fmt::format("{},{},{},{}\n", sm.label, csvNumber(sm.ms), csvNumber(sm.rmse),
                          front ? 1 : 0);
  }
  if (auto s = io::writeFileAtomic(out / "pareto.csv", pareto); !s) {
    printError("bench", s.error().message);
    return kExitFailure;
  }
  md += "\n## The Cartesian-resampling baseline\n\nThe spherical grid resampled into a box (east, "
        "north, up at the extent's centre) with voxels the size of the data's cells there "
        "(scale 1; grown where the box would exceed 2^26 voxels), ray-cast with half-voxel "
        "steps. It is resampled again for every k.\n\n| k | voxels | memory (RG32F) | voxel "
        "scale | resampling time (CPU) |\n|---|---|---|---|---|\n";
  for (const auto& [k, b] : baselines) {
    const auto& box = b.volume.box;
    md += fmt::format("| {} | {}x{}x{} | {:.0f} MB | {:.2f} | {:.2f} s |\n", k, box.nx, box.ny,
                      box.nz, double(box.nx * box.ny * box.nz) * 8.0 / 1.0e6, b.scale,
                      b.volume.seconds);
  }
  md += fmt::format("\nThe spherical volume texture itself: {}x{}x{}, {:.0f} MB as RG32F, for every "
                    "k.\n",
                    loaded.placement.nx, loaded.placement.ny, loaded.placement.nz,
                    double(loaded.placement.nx * loaded.placement.ny * loaded.placement.nz) * 8.0 / 1.0e6);
  if (auto s = io::writeFileAtomic(out / "summary.md", md); !s) {
    printError("bench", s.error().message);
    return kExitFailure;
  }

  // Plots with gnuplot when it is installed (gnuplot-nox).
  if (std::system("command -v gnuplot >/dev/null 2>&1") == 0) {
    std::string gp = fmt::format(
        "set datafile separator ','\nset terminal pngcairo size 900,600\nset key outside\n"
        "set key noautotitle\n"
        "set output '{0}/fps_vs_distance.png'\nset xlabel 'distance (km)'\nset ylabel 'frames per "
        "second (GPU time)'\nset title 'adaptive/0.5 (solid) and paper/128 (dashed), one curve per "
        "exaggeration'\nplot ",
        out.string());
    // Each curve from its own rows (awk picks them), so that gnuplot joins its points.
    for (std::size_t i = 0; i < ks.size(); ++i)
      gp += fmt::format(
          "{0}\"< awk -F, '$1 == \\\"adaptive\\\" && $2 == 0.5 && $3 == \\\"r32f\\\" && $5 == {2}' "
          "{1}/results.csv\" using 4:(1000/$8) with linespoints lw 2 lt {3} pt 7 ps 0.6 "
          "title 'k={2} adaptive', "
          "\"< awk -F, '$1 == \\\"paper\\\" && $2 == 128 && $5 == {2}' {1}/results.csv\" "
          "using 4:(1000/$8) with linespoints lw 2 lt {3} dt 2 pt 6 ps 0.6 title 'k={2} paper'",
          i ? ", " : "", out.string(), ks[i], i + 1);
    gp += fmt::format(
        "\nset key autotitle columnhead\nset output '{0}/error_vs_time.png'\nset xlabel 'GPU ms per frame'\nset "
        "ylabel 'RMSE (8-bit units)'\nset logscale x\nset title 'error against time, "
        "every view'\nplot '{0}/results.csv' using (strcol(1) eq 'paper' ? $8 : 1/0):13 with "
        "points title 'paper', '{0}/results.csv' using (strcol(1) eq 'adaptive' && strcol(3) eq "
        "'r32f' ? $8 : 1/0):13 with points title 'adaptive (r32f)', '{0}/results.csv' using (strcol(1) eq "
        "'adaptive-noskip' ? $8 : 1/0):13 with points title 'adaptive, no skipping'\n"
        "set output '{0}/pareto.png'\nset title 'median over views: the Pareto front of "
        "time and error'\nset key inside top right noautotitle\nset termoption noenhanced\n"
        "set logscale y\n"
        "plot '< sort -t, -k2 -g {0}/pareto.csv | grep \",1$\"' using 2:3 with linespoints lw 2 "
        "pt 7 title 'Pareto front', '{0}/pareto.csv' using 2:3:1 with labels offset 0,1 "
        "font ',9' notitle, '{0}/pareto.csv' using 2:3 with points pt 6 ps 1.5 title "
        "'configurations'\n",
        out.string());
    const std::filesystem::path script = out / "plots.gp";
    if (auto s = io::writeFileAtomic(script, gp); s)
      if (std::system(("gnuplot '" + script.string() + "' 2>/dev/null").c_str()) != 0)
        spdlog::warn("bench: gnuplot failed; plots skipped");
  } else {
    spdlog::warn(
        "bench: gnuplot not found, plots skipped (install the Debian package gnuplot-nox)");
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("%s (%zu measurements in %.0f s)\n", (out / "results.csv").string().c_str(),
              rows.size(), seconds);
  return kExitOk;
}

}  // namespace atmo::app
