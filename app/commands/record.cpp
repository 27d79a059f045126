// atmoglobe record: a camera path's frames, headless (EGL), each written atomically as
// frame_NNNNNN.png with a manifest; resumable (frames already there and whole are kept),
// deterministic (a frame depends on its film time only), and split by --frames A:B or
// --shard K/N so several processes or machines share a film. docs/RECORDING.md.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "atmoglobe/film/interpolation.hpp"
#include "atmoglobe/io/atomic_file.hpp"
#include "atmoglobe/io/image.hpp"
#include "atmoglobe/scene/renderer.hpp"
#include "cli/command_line.hpp"
#include "cli/options.hpp"
#include "cli/report.hpp"
#include "commands/commands.hpp"
#include "commands/encoder.hpp"
#include "commands/headless.hpp"
#include "commands/legend.hpp"
#include "cli/globe_options.hpp"
#include "cli/outputs.hpp"

namespace atmo::app {

namespace {

struct RecordCommand {
  std::string path;  // the camera path file
  ViewOptionsText view;
  bool sizeGiven = false;  // --size was given (else the path's film size)
  std::string out;         // the frames' folder
  double fps = 0.0;        // 0: the path's
  std::string frames;      // "A:B"
  std::string shard;       // "K/N"
  std::string cameras;     // FILE.csv
  std::string encode;      // a folder of frames to join into --out FILE.mp4
  int crf = 20;            // the MP4's quality (x264 CRF)
  int supersample = 1;     // render S×S larger, filter down
  LegendOptions legend;
};

namespace fs = std::filesystem;

// 64-bit FNV-1a of a file's bytes: the manifest names the path file it was made from.
std::string fingerprint(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return fmt::format("{:016x}", h);
}

// The eye kept above the terrain drawn at the frame's k, as the viewer keeps it.
film::Pose aboveTerrain(film::Pose p, const ViewOptions& o) {
  const auto* terrain = o.globe.terrain.get();
  if (!terrain || !o.frame.layers.has(scene::Layer::Terrain)) return p;
  const double ground =
      globe::lowestEyeHeight(terrain, p.longitudeRadians, p.latitudeRadians, p.exaggeration);
  if (p.heightMeters >= ground) return p;
  p.heightMeters = ground;
  p.positionMeters = geo::toCartesian({p.longitudeRadians, p.latitudeRadians, ground});
  return p;
}

std::string frameName(std::size_t frame) { return fmt::format("frame_{:06}.png", frame); }

// A frame already written whole: a PNG of the film's size, every chunk's CRC right (its
// pixels are not decoded: resuming a long film reads each frame once, io::pngIsWhole).
bool frameDone(const fs::path& file, int width, int height) {
  std::error_code ec;
  if (!fs::is_regular_file(file, ec)) return false;
  return io::pngIsWhole(file, width, height);
}

// Progress on stderr: a bar on a terminal, a line per 5 % otherwise; information, so not shown
// under --log-level warn or quieter.
class Progress {
 public:
  Progress(std::size_t total) : total_(total), start_(std::chrono::steady_clock::now()) {}
  void step(std::size_t done) {
    if (!spdlog::default_logger()->should_log(spdlog::level::info)) return;
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double rate = s > 0.0 ? double(done) / s : 0.0;
    const double eta = rate > 0.0 ? double(total_ - done) / rate : 0.0;
    const int percent = total_ ? int(100 * done / total_) : 100;
    if (isatty(2)) {
      const int width = 30, filled = width * percent / 100;
      std::fprintf(stderr, "\rrecord [%s%s] %zu/%zu frames, %.2f frames/s, ETA %.0f s ",
                   std::string(std::size_t(filled), '#').c_str(),
                   std::string(std::size_t(width - filled), '.').c_str(), done, total_, rate, eta);
      if (done == total_) std::fprintf(stderr, "\n");
    } else if (percent / 5 > lastStep_ || done == total_) {
      lastStep_ = percent / 5;
      std::fprintf(stderr, "record: %zu/%zu frames (%d %%), %.2f frames/s, ETA %.0f s\n", done,
                   total_, percent, rate, eta);
    }
  }

 private:
  std::size_t total_;
  std::chrono::steady_clock::time_point start_;
  int lastStep_ = -1;
};

// Pixels a side a frame may be rendered at, as a multiple of the film's.
constexpr Limits<int> kSupersampleLimits{1, 4};

bool isMp4(const std::string& path) {
  std::string e = fs::path(path).extension().string();
  for (char& c : e) c = char(std::tolower(static_cast<unsigned char>(c)));
  return e == ".mp4";
}

// record --encode DIR --out FILE.mp4: the folder's frames 0 .. N−1, all there, one size; the
// frame rate from --fps or the folder's manifests.
Status runEncode(const RecordCommand& cmd) {
  if (!isMp4(cmd.out)) {
    return makeUsageError(fmt::format("--out '{}': expected a FILE.mp4 for --encode", cmd.out));
  }
  if (auto s = checkOutputs({{"--out", cmd.out, ".mp4"}}, {}); !s) return asUsage(s.error());
  const fs::path dir(cmd.encode);
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) {
    return makeUsageError(fmt::format("--encode {}: not a folder of frames", cmd.encode));
  }
  std::size_t count = 0, highest = 0;
  double fps = cmd.fps;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() == 16 && name.rfind("frame_", 0) == 0 && name.ends_with(".png")) {
      if (auto n = parseInteger(name.substr(6, 6))) {
        ++count;
        highest = std::max(highest, std::size_t(*n));
      }
    } else if (name.rfind("manifest", 0) == 0 && name.ends_with(".json") && fps == 0.0) {
      std::ifstream in(entry.path());
      const auto m = nlohmann::json::parse(in, nullptr, false);
      if (m.is_object() && m.contains("fps") && m.at("fps").is_number()) fps = m.at("fps").get<double>();
    }
  }
  if (count == 0 || highest + 1 != count) {
    std::size_t missing = 0;
    while (count > 0 && fs::exists(dir / frameName(missing))) ++missing;
    return makeError(count == 0
                             ? fmt::format("--encode {}: no frame_000000.png in it", cmd.encode)
                             : fmt::format("--encode {}: {} missing (frames up to {} are there); "
                                           "expected every frame, e.g. all shards finished",
                                           cmd.encode, frameName(missing), highest));
  }
  if (!film::kFpsLimits.contains(fps)) {
    return makeUsageError(fmt::format("--encode {}: no frame rate (expected --fps, or a manifest "
                                     "from record)", cmd.encode));
  }
  const auto size = io::pngSize(dir / frameName(0));
  for (std::size_t f = 0; f < count; ++f)
    if (io::pngSize(dir / frameName(f)) != size || !size) {
      return makeError(fmt::format("--encode {}: {} is not a PNG of the first frame's size",
                                       cmd.encode, frameName(f)));
    }
  if (size->first % 2 != 0 || size->second % 2 != 0) {
    return makeError(fmt::format("--encode {}: frames of {}x{}; an MP4 needs even sides",
                                     cmd.encode, size->first, size->second));
  }
  if (auto s = encodeFolder(cmd.encode, count, fps, cmd.crf, cmd.out); !s) {
    return asFailure(s.error());
  }
  std::printf("%s\n", cmd.out.c_str());
  return Ok{};
}

// A recording as checked before anything is read: the path, the options, the frames to draw
// and where they go.
struct Plan {
  film::CameraPath path;
  std::vector<std::shared_ptr<const globe::Model>> trackModels;  // path.models' files, in order
  double modelMinPixels = 0.0;                                    // --model-min-px
  ViewOptions options;
  IndexRange range;
  std::size_t total = 0;  // the film's frames
  bool film = false;      // --out FILE.mp4 (else a folder of frames)
  fs::path dir;           // the frames' folder
};

// Every option checked, the outputs included, before anything is read or made.
Result<Plan> planRecording(const RecordCommand& cmd) {
  if (cmd.path.empty()) return makeUsageError("PATH: expected a camera path file (or --encode DIR)");
  if (cmd.out.empty() && cmd.cameras.empty())
    return makeUsageError("--out DIR or --cameras FILE.csv: expected at least one");
  Plan plan;
  plan.film = isMp4(cmd.out);
  if (plan.film && (!cmd.frames.empty() || !cmd.shard.empty()))
    return makeUsageError("--frames, --shard: an MP4 is the whole film; expected --out DIR for a "
                          "part (then --encode DIR --out FILE.mp4)");
  auto path = film::loadCameraPath(cmd.path);
  if (!path) return path.error();
  plan.path = std::move(path.value());
  if (cmd.fps != 0.0) {
    if (!film::kFpsLimits.contains(cmd.fps))
      return makeUsageError(fmt::format("--fps {}: expected {} .. {}", cmd.fps,
                                        film::kFpsLimits.min, film::kFpsLimits.max));
    plan.path.film.fps = cmd.fps;
  }
  ViewOptionsText text = cmd.view;
  if (!cmd.sizeGiven) text.size = fmt::format("{}x{}", plan.path.film.widthPx, plan.path.film.heightPx);
  auto options = validate(text);
  if (!options) return asUsage(options.error());
  plan.options = std::move(options.value());
  plan.total = plan.path.frameCount();
  auto range = indexRange(cmd.frames, cmd.shard, plan.total, "--frames", "the film's frames");
  if (!range) return asUsage(range.error());
  plan.range = range.value();
  // The outputs: the folder (made later if its parent exists), the cameras file.
  std::vector<std::string> inputs = inputFiles(cmd.view);
  inputs.push_back(cmd.path);
  if (auto s = checkOutputs(
          {{"--cameras", cmd.cameras, ".csv"}, {"--out", plan.film ? cmd.out : "", ".mp4"}}, inputs);
      !s)
    return asUsage(s.error());
  plan.dir = cmd.out;
  if (!cmd.out.empty() && !plan.film) {
    std::error_code ec;
    const fs::path parent = fs::absolute(plan.dir, ec).parent_path();
    if (fs::exists(plan.dir, ec) && !fs::is_directory(plan.dir, ec))
      return makeUsageError(
          fmt::format("--out {}: not a folder; expected a folder for the frames", cmd.out));
    if (!fs::exists(plan.dir, ec) && !fs::is_directory(parent, ec))
      return makeUsageError(
          fmt::format("--out {}: its folder {} does not exist", cmd.out, parent.string()));
  }
  return plan;
}

// --cameras: every frame's camera as drawn (kept above the terrain), one CSV row a frame.
Status writeCameras(const RecordCommand& cmd, const Plan& plan, const film::PathInterpolator& interp) {
  std::string csv =
      "frame,film_s,lon_deg,lat_deg,height_m,heading_deg,pitch_deg,roll_deg,fov_deg,data_time,vscale\n";
  for (std::size_t f = plan.range.first; f < plan.range.end; ++f) {
    const film::Pose p = aboveTerrain(interp.frame(f), plan.options);
    fmt::format_to(std::back_inserter(csv),
                   "{},{:.6f},{:.9f},{:.9f},{:.3f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f},{:.6f}\n", f,
                   plan.path.keys.front().timeSeconds + double(f) / plan.path.film.fps,
                   geo::degrees(p.longitudeRadians), geo::degrees(p.latitudeRadians),
                   p.heightMeters, geo::degrees(p.headingRadians), geo::degrees(p.pitchRadians),
                   geo::degrees(p.rollRadians), geo::degrees(p.fovRadians), p.dataTime,
                   p.exaggeration);
  }
  if (auto s = io::writeFileAtomic(cmd.cameras, csv); !s) return asFailure(s.error());
  std::printf("%s\n", cmd.cameras.c_str());
  return Ok{};
}

// Where the frames go: the PNG folder (made now, once everything is known to fit: a refused
// recording makes none), or the MP4 encoder.
struct FrameSink {
  std::optional<Mp4Encoder> encoder;
  std::size_t kept = 0;  // frames already there and whole, not drawn again
};

Result<FrameSink> openSink(const RecordCommand& cmd, const Plan& plan) {
  FrameSink sink;
  if (!plan.film) {
    std::error_code ec;
    fs::create_directory(plan.dir, ec);
    if (ec)
      return makeError(fmt::format("--out {}: cannot make the folder: {}", cmd.out, ec.message()));
    return sink;
  }
  auto started = Mp4Encoder::start(cmd.out, plan.options.widthPx, plan.options.heightPx,
                                   plan.path.film.fps, cmd.crf);
  if (!started) return started.error();
  sink.encoder.emplace(std::move(started.value()));
  return sink;
}

// Frame f's models: the --model ones where they stand, each track's where it is then.
std::vector<globe::PlacedModel> modelsAt(const Plan& plan, std::size_t f) {
  return modelsOnFilm(plan.options.globe.models, plan.path, plan.trackModels,
                      plan.path.keys.front().timeSeconds + double(f) / plan.path.film.fps,
                      plan.modelMinPixels);
}

// Draws the frames of the plan's range into the sink; a folder's frames already whole are kept.
Status drawFrames(const RecordCommand& cmd, const Plan& plan, const film::PathInterpolator& interp,
                  scene::Renderer& renderer, scene::FrameSettings frame, FrameSink& sink) {
  const ViewOptions& o = plan.options;
  const int width = o.widthPx, height = o.heightPx, ss = cmd.supersample;
  Progress progress(plan.range.end - plan.range.first);
  std::optional<LegendText> legend = legendFor(o, cmd.legend, o.volume.time);
  std::optional<volume::LoadedField> field = o.field;  // moved to each frame's data time
  std::optional<LegendPainter> painter;
  if (legend) {
    auto made = LegendPainter::create();
    if (!made) return made.error();
    painter.emplace(std::move(made.value()));
  }
  for (std::size_t f = plan.range.first; f < plan.range.end; ++f) {
    const fs::path file = plan.dir / frameName(f);
    if (!plan.film && frameDone(file, width, height)) {
      ++sink.kept;
      progress.step(f - plan.range.first + 1);
      continue;
    }
    const film::Pose pose = aboveTerrain(interp.frame(f), o);
    frame.exaggeration = pose.exaggeration;
    if (!plan.trackModels.empty() || o.tubes)
      renderer.setModels(withTubes(modelsAt(plan, f), o.tubes.get(), frame.exaggeration));
    if (legend) legend->time = legendTime(*legendDataset(o), pose.dataTime);
    if (legend && cmd.legend.scaleBar) legend->metersPerPixel = scaleFor(pose.camera(width, height));
    if (o.loaded) {
      // The frame's data time, waited for: a recording never shows a stale step.
      const auto& d = o.loaded->stream->dataset();
      const double t = std::clamp(pose.dataTime, 0.0, double(d.time().size() - 1));
      if (o.bricks) {  // the bricks this frame's camera needs (those resident stay)
        if (auto s = applyPages(o, renderer, pose.camera(width * ss, height * ss), frame, t, false); !s)
          return makeError(fmt::format("frame {}: {}", f, s.error().message));
      } else {
        auto steps = volume::stepsAt(*o.loaded->stream, t);
        if (!steps) return makeError(fmt::format("frame {}: {}", f, steps.error().message));
        renderer.setVolume(steps.value(), o.loaded->format, o.loaded->placement.wraps());
      }
    }
    if (field) {  // the 2D field at the frame's data time too
      const auto& d = *field->dataset;
      auto moved = volume::moveField(*field, std::clamp(pose.dataTime, 0.0, double(d.time().size() - 1)));
      if (!moved) return makeError(fmt::format("frame {}: {}", f, moved.error().message));
      if (auto s = moved.value() ? applyField(*field, renderer, frame) : Status(Ok{}); !s) return s;
      frame.field->blend = field->blend;
    }
    if (auto s = applyGlyphs(o.glyphs.get(), renderer, pose.camera(width * ss, height * ss),
                             frame.exaggeration, std::max(pose.dataTime, 0.0));
        !s)
      return makeError(fmt::format("frame {}: {}", f, s.error().message));
    if (auto s = renderer.render(pose.camera(width * ss, height * ss), frame); !s)
      return makeError(fmt::format("frame {}: {}", f, s.error().message));
    io::Image picture = io::downsample(renderer.readOutput(), ss);
    if (legend) painter->draw(picture, *legend);
    if (auto s = plan.film ? sink.encoder->write(picture) : io::writePng(file, picture); !s)
      return asFailure(s.error());
    progress.step(f - plan.range.first + 1);
  }
  return Ok{};
}

// The manifest: what the frames are (one per shard, so shards never write one file).
Status writeManifest(const RecordCommand& cmd, const Plan& plan, std::size_t kept,
                     const std::string& renderer) {
  std::ifstream in(cmd.path);
  std::stringstream pathText;
  pathText << in.rdbuf();
  nlohmann::ordered_json m = {
      {"format", "atmoglobe recording"},
      {"version", 1},
      {"path", cmd.path},
      {"path_fnv1a64", fingerprint(pathText.str())},
      {"size", fmt::format("{}x{}", plan.options.widthPx, plan.options.heightPx)},
      {"fps", plan.path.film.fps},
      {"frames_total", plan.total},
      {"frames", {plan.range.first, plan.range.end}},
      {"frames_kept", kept},
      {"supersample", cmd.supersample},
      {"software", "atmoglobe 0.1.0"},
      {"renderer", renderer}};
  const std::string manifest =
      cmd.shard.empty() && cmd.frames.empty()
          ? "manifest.json"
          : fmt::format("manifest_{:06}-{:06}.json", plan.range.first, plan.range.end);
  if (auto s = io::writeFileAtomic(plan.dir / manifest, m.dump(2) + "\n"); !s)
    return asFailure(s.error());
  std::printf("%s\n", (plan.dir / manifest).string().c_str());
  return Ok{};
}

Status runRecord(const RecordCommand& cmd) {
  if (!kCrfLimits.contains(cmd.crf))
    return makeUsageError(
        fmt::format("--crf {}: expected {} .. {}", cmd.crf, kCrfLimits.min, kCrfLimits.max));
  if (!kSupersampleLimits.contains(cmd.supersample))
    return makeUsageError(fmt::format("--supersample {}: expected {} .. {}", cmd.supersample,
                                      kSupersampleLimits.min, kSupersampleLimits.max));
  if (!cmd.encode.empty()) return runEncode(cmd);
  auto plan = planRecording(cmd);
  if (!plan) return plan.error();
  ViewOptions& o = plan->options;
  // --time as a date: the keys without a data time are at its step, so it is needed now.
  if (!o.volume.date.empty())
    if (auto s = openDataOnce(o); !s) return s;
  const film::PathInterpolator interp(plan->path, o.volume.time, o.frame.exaggeration);
  // The terrain first: the cameras written are the ones drawn, kept above it.
  auto globe = loadGlobe(cmd.view.globe, o.frame.layers);
  if (!globe) return globe.error();
  o.globe = std::move(globe.value());
  auto tracked = loadTrackModels(plan->path, cmd.path);
  if (!tracked) return tracked.error();
  plan->trackModels = std::move(tracked.value());
  plan->modelMinPixels = cmd.view.globe.modelMinPixels;
  if (!cmd.cameras.empty())
    if (auto s = writeCameras(cmd, *plan, interp); !s) return s;
  if (cmd.out.empty()) return Ok{};
  // One level for the whole film (and every shard the same): the finest any frame wants, over
  // the part of the grid any frame sees, from the path's frames (all of them, or 600 evenly
  // spread over a longer path: the part in view is widened a sixteenth, more than a camera
  // moves between two of them).
  constexpr std::size_t kMostLevelViews = 600;
  const std::size_t views = std::min(plan->total, kMostLevelViews);
  for (std::size_t i = 0; i < views; ++i) {
    const std::size_t f = views > 1 ? i * (plan->total - 1) / (views - 1) : 0;
    const film::Pose pose = aboveTerrain(interp.frame(f), o);
    o.levelViews.emplace_back(pose.camera(o.widthPx, o.heightPx), pose.exaggeration);
  }
  if (auto s = openVolumeData(o); !s) return s.error();  // the globe is loaded above
  auto headless = startHeadless(o, o.widthPx * cmd.supersample, o.heightPx * cmd.supersample,
                                cmd.supersample > 1 ? "--size times --supersample" : "--size");
  if (!headless) return headless.error();
  scene::FrameSettings frame = o.frame;
  if (auto s = applyVolume(o, *headless->renderer, frame); !s) return s.error();
  frame.waitForTiles = true;  // a recording shows every frame finished
  auto sink = openSink(cmd, *plan);
  if (!sink) return sink.error();
  if (auto s = drawFrames(cmd, *plan, interp, *headless->renderer, frame, *sink); !s) return s;
  if (plan->film) {
    if (auto s = sink->encoder->finish(); !s) return asFailure(s.error());
    std::printf("%s\n", cmd.out.c_str());
    return Ok{};
  }
  return writeManifest(cmd, *plan, sink->kept, headless->device().info().renderer);
}

CLI::App* addRecord(CLI::App& app, RecordCommand& cmd) {
  CLI::App* c = app.add_subcommand(
      "record", "A camera path's frames, headless (EGL): resumable, deterministic, split by "
                "--frames or --shard");
  c->add_option("PATH", cmd.path, "The camera path file (docs/RECORDING.md)");
  addViewOptions(*c, cmd.view, "1280x720");
  c->add_option("--out", cmd.out,
                "DIR: the folder for frame_NNNNNN.png and the manifest; FILE.mp4: the film "
                "(H.264, through ffmpeg)");
  c->add_option("--encode", cmd.encode,
                "DIR: join the frames of a finished folder (shards included) into --out FILE.mp4");
  c->add_option("--crf", cmd.crf, "The MP4's quality, x264's CRF (0 lossless .. 51)")
      ->capture_default_str();
  c->add_option("--supersample", cmd.supersample,
                "S: render S×S times the pixels and filter down (clean thin lines), 1..4")
      ->capture_default_str();
  c->add_option("--fps", cmd.fps, "Frames per second (default: the path's)");
  addLegendOptions(*c, cmd.legend);
  c->add_option("--frames", cmd.frames, "A:B: only frames A .. B-1 of the film (B may be empty)");
  c->add_option("--shard", cmd.shard, "K/N: only the K-th (0-based) of N equal shares of the frames");
  c->add_option("--cameras", cmd.cameras,
                "FILE.csv: every frame's camera (lon, lat, height, heading, pitch, roll, data time, k)");
  return c;
}

// --size given (else the path's film size), then record.
Status runRecordParsed(RecordCommand& cmd, const CLI::App& parsed) {
  cmd.sizeGiven = parsed.count("--size") > 0;
  return runRecord(cmd);
}

}  // namespace

std::unique_ptr<Command> makeRecordCommand() {
  return commandOf<RecordCommand>(addRecord, runRecordParsed);
}

}  // namespace atmo::app
