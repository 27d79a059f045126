#include "cli/volume_options.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <cmath>

#include "atmoglobe/data/time_axis.hpp"

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/data/levels.hpp"
#include "atmoglobe/volume/level_choice.hpp"
#include "cli/command_line.hpp"

namespace atmo::app {

namespace {

// --field and its colours and opacity.
void addSectionOptions(CLI::App& c, VolumeOptionsText& t) {
  c.add_option("--section", t.section,
               fmt::format("A vertical section along great-circle segments, drawn as a curtain "
                           "from the bottom to the top of the data: \"LON,LAT;LON,LAT;...\" "
                           "(2 to {} points, degrees)",
                           volume::kMaxSectionPoints));
  c.add_option("--section-tf", t.sectionTf, transferHelp("The section's colours", "default viridis"));
  c.add_option("--section-range", t.sectionRange,
               "MIN,MAX of the section's colours (default: the 1st-99th percentile of the values along it)");
  c.add_option("--section-opacity", t.sectionOpacity,
               fmt::format("The curtain's opacity ({}..{}); below 1 the volume behind it shows "
                           "through, in depth order",
                           volume::kSliceOpacityLimits.min, volume::kSliceOpacityLimits.max))
      ->capture_default_str();
}

void addFieldOptions(CLI::App& c, VolumeOptionsText& t) {
  c.add_option("--field", t.field,
               "A 2D variable of DATA (lon/lat, with or without time) drawn as a coloured layer "
               "over the ground, under the volume (default: none; a file of 2D fields only draws "
               "its first, or --var)");
  c.add_option("--field-tf", t.fieldTf, transferHelp("The field's colours", "default by variable"));
  c.add_option("--field-range", t.fieldRange,
               "MIN,MAX of the field's colours (default: the 1st-99th percentile of the step's "
               "values)");
  c.add_option("--field-opacity", t.fieldOpacity,
               fmt::format("The field's opacity over the ground ({}..{}, default 1)",
                           volume::kFieldOpacityLimits.min, volume::kFieldOpacityLimits.max));
}

}  // namespace

void addVolumeOptions(CLI::App& c, VolumeOptionsText& t) {
  using volume::kSampleLimits;
  using volume::kStepVoxelLimits;
  c.add_option("--var", t.variable, std::string("Variable to draw (") + kDefaultVariableWords + ")");
  addTimeOption(c, t.time, t.date);
  c.add_option("--tf", t.transfer, transferHelp("Transfer function", "default by variable"));
  c.add_option("--range", t.range,
               "MIN,MAX value range of the transfer function (default: the 1st-99th percentile "
               "of the step's values, of where a mostly-zero field is present; symmetric for "
               "diverging)");
  c.add_option("--method", t.method, "adaptive or paper")->capture_default_str();
  c.add_option("--samples", t.samples,
               fmt::format("Samples per ray for --method paper ({}..{})", kSampleLimits.min,
                           kSampleLimits.max))
      ->capture_default_str();
  c.add_option("--step", t.step,
               fmt::format("Step in voxels for --method adaptive ({}..{})", kStepVoxelLimits.min,
                           kStepVoxelLimits.max))
      ->capture_default_str();
  c.add_option("--format", t.format, "Texture format: r32f, r16f or r8")->capture_default_str();
  c.add_option("--extent", t.extent,
               "W,S,E,N degrees: place the data on another extent (west > "
               "east crosses the antimeridian)");
  c.add_option("--grid", t.grid, "Grid of synthetic:isabel, NXxNYxNZ (default 500x500x100)");
  addResampleOption(c, t.resample);
  c.add_flag("--no-skipping", t.noSkipping, "Adaptive method without empty-space skipping");
  c.add_flag("--no-preintegration", t.noPreintegration,
             "Adaptive method without pre-integrated segments (the transfer function at each "
             "segment's mean value)");
  c.add_flag("--no-early-stop", t.noEarlyStop, "Adaptive method without early ray termination");
  c.add_option("--iso", t.iso,
               fmt::format("Isosurfaces of the variable: V[:COLOR[:OPACITY]],... (up to {}; "
                           "COLOR #RRGGBB or {}; OPACITY 0..1)",
                           volume::kMaxIsoSurfaces, fmt::join(volume::isoColorNames(), ", ")))
      ->each([&t](const std::string&) { t.isoGiven = true; });
  c.add_flag("--iso-only", t.isoOnly, "Draw the --iso surfaces without the volume");
  c.add_option("--slice", t.slice,
               "A horizontal slice of the variable at HEIGHT_M metres above sea level, drawn at "
               "R + h*k with the globe (also without the volume layer)");
  c.add_option("--slice-pressure", t.slicePressure,
               "A slice at a pressure level in hPa, for data on pressure levels (at the level's "
               "standard-atmosphere altitude, where the data's levels are)");
  c.add_option("--slice-agl", t.sliceAgl,
               "A slice at HEIGHT_M metres above the data's ground (data that says where its "
               "ground is: the synthetic Isabel's terrain)");
  c.add_option("--slice-tf", t.sliceTf, transferHelp("The slice's colours", "default viridis"));
  c.add_option("--slice-range", t.sliceRange,
               "MIN,MAX of the slice's colours (default: the 1st-99th percentile of the values on it)");
  c.add_option("--slice-opacity", t.sliceOpacity,
               fmt::format("The slice's opacity ({}..{}); below 1 the volume behind it shows "
                           "through, in depth order",
                           volume::kSliceOpacityLimits.min, volume::kSliceOpacityLimits.max))
      ->capture_default_str();
  addSectionOptions(c, t);
  addFieldOptions(c, t);
  c.add_option("--level", t.level,
               fmt::format("Level of detail: auto (the finest whole level within the memory "
                           "budget, and for a picture no finer than --pixel-error needs), "
                           "bricks (each part of the view at the level --pixel-error "
                           "needs there, from a pool of bricks within the memory budget), or 0 "
                           "(the file's grid) .. {}, each halving the horizontal axes",
                           data::kMostDetailLevel))
      ->capture_default_str();
  c.add_option("--pixel-error", t.pixelError,
               fmt::format("Screen-space error a picture's level is chosen by: the largest "
                           "voxel at the nearest visible point, pixels ({}..{})",
                           volume::kPixelErrorLimits.min, volume::kPixelErrorLimits.max))
      ->capture_default_str();
  c.add_option("--brick-rule", t.brickRule,
               "With --level bricks: detail (each part at the level --pixel-error needs, finer "
               "where the transfer function changes over its values) or pixels (the "
               "screen-space error alone)")
      ->capture_default_str();
  c.add_flag("--polar-gap", t.polarGap,
             "Show the gap between a global grid's last latitude row and the pole as it is "
             "(default: closed to the pole by the ring mean of that row)");
}

namespace {

// --level auto|N and --pixel-error PX into @p r.
Status parseLevelOptions(const VolumeOptionsText& t, volume::VolumeRequest& r) {
  if (t.level == "bricks") {
    r.bricks = true;
  } else if (t.level != "auto") {
    const auto level = parseInteger(t.level);
    if (!level || *level < 0 || *level > data::kMostDetailLevel)
      return makeUsageError(fmt::format("--level '{}': expected auto, bricks or 0 .. {}", t.level,
                                        data::kMostDetailLevel));
    r.level = int(*level);
  }
  if (!volume::kPixelErrorLimits.contains(t.pixelError))
    return makeUsageError(fmt::format("--pixel-error {}: expected {} .. {} pixels", t.pixelError,
                                      volume::kPixelErrorLimits.min,
                                      volume::kPixelErrorLimits.max));
  if (t.brickRule != "detail" && t.brickRule != "pixels")
    return makeUsageError(fmt::format("--brick-rule {}: expected detail or pixels", t.brickRule));
  r.refineByDetail = t.brickRule == "detail";
  r.pixelError = t.pixelError;
  return Ok{};
}

// "MIN,MAX" with MIN < MAX for @p option; empty text: none asked for.
Result<std::optional<volume::ValueRange>> parseRange(const std::string& option,
                                                     const std::string& text) {
  if (text.empty()) return std::optional<volume::ValueRange>{};
  auto v = parseNumberList(option, text, 2, "MIN,MAX with MIN < MAX");
  if (!v) return makeUsageError(v.error().message);
  if (!((*v)[0] < (*v)[1]))
    return makeUsageError(fmt::format("{} '{}': expected MIN < MAX", option, text));
  return std::optional<volume::ValueRange>{volume::ValueRange{(*v)[0], (*v)[1]}};
}

// A surface's colours: a preset or FILE.json, and its range.
Status parseColours(const std::string& tf, const std::string& rangeOption, const std::string& range,
                    volume::TransferRequest& out) {
  (isTransferFile(tf) ? out.file : out.preset) = tf;
  auto r = parseRange(rangeOption, range);
  if (!r) return r.error();
  out.range = r.value();
  return Ok{};
}

// --field, --field-tf, --field-range and --field-opacity into @p r (any of them asks for a field).
Status parseField(const VolumeOptionsText& t, volume::VolumeRequest& r) {
  const bool opacityGiven = !std::isnan(t.fieldOpacity);
  if (t.field.empty() && t.fieldTf.empty() && t.fieldRange.empty() && !opacityGiven) return Ok{};
  volume::FieldRequest field;
  field.variable = t.field;
  if (auto s = parseColours(t.fieldTf, "--field-range", t.fieldRange, field.transfer); !s) return s;
  if (opacityGiven) {
    if (!volume::kFieldOpacityLimits.contains(t.fieldOpacity))
      return makeUsageError(fmt::format("--field-opacity {}: expected {} .. {}", t.fieldOpacity,
                                        volume::kFieldOpacityLimits.min,
                                        volume::kFieldOpacityLimits.max));
    field.opacity = t.fieldOpacity;
  }
  r.field = std::move(field);
  return Ok{};
}

}  // namespace

void resolveVariable(volume::VolumeRequest& request, const data::Dataset& dataset) {
  if (!request.variable.empty()) return;
  request.variable = data::defaultVariable(dataset);
  if (request.variable != "QCLOUD" && !request.variable.empty())
    spdlog::info("{}: no QCLOUD; drawing {}, its first 3D variable (--var names another)",
                 dataset.source(), request.variable);
}

Status resolveTime(volume::VolumeRequest& request, const data::Dataset& dataset) {
  if (request.date.empty()) return Ok{};
  const std::string date = request.date;
  if (auto s = volume::resolveDate(request, dataset); !s) return s;
  spdlog::info("--time {}: step {:.4g} of {}", date, request.time, dataset.source());
  return Ok{};
}

Result<std::shared_ptr<const data::Dataset>> openLogged(const std::string& data,
                                                       const data::OpenOptions& open) {
  auto dataset = data::openDataset(data, open);
  if (!dataset) return dataset.error();
  for (const auto& w : dataset.value()->warnings()) spdlog::warn("{}", w);
  return std::shared_ptr<const data::Dataset>(std::move(dataset.value()));
}

Result<volume::LoadedVolume> loadFrom(std::shared_ptr<const data::Dataset> dataset,
                                      volume::VolumeRequest request) {
  resolveVariable(request, *dataset);
  if (auto s = resolveTime(request, *dataset); !s) return s.error();
  return volume::loadVolume(std::move(dataset), request);
}

Result<volume::LoadedVolume> openAndLoad(const std::string& data, const data::OpenOptions& open,
                                         volume::VolumeRequest request) {
  auto dataset = openLogged(data, open);
  if (!dataset) return dataset.error();
  return loadFrom(std::move(dataset.value()), std::move(request));
}

Result<volume::SectionRequest> parseSectionRequest(const std::string& points, const std::string& tf,
                                                   const std::string& range,
                                                   const SectionOptionNames& names) {
  auto parsed = volume::parseSectionPoints(names.points, points);
  if (!parsed) return parsed.error();
  volume::SectionRequest section;
  section.points = std::move(parsed.value());
  section.pathOption = names.points;
  section.coloursOption = names.tf;
  if (auto s = parseColours(tf, names.range, range, section.transfer); !s) return s.error();
  return section;
}

namespace {

// --time: a step (>= 0), or a date (checked here; made a step once the data is open).
Status parseTime(const VolumeOptionsText& t, volume::VolumeRequest& r) {
  if (!(t.time >= 0.0) || !std::isfinite(t.time))
    return makeError(fmt::format("--time {}: expected a step index >= 0", t.time));
  r.time = t.time;
  if (!t.date.empty() && !data::isoSeconds(t.date))
    return makeError(fmt::format(
        "--time {}: expected a step index >= 0 or a date and time (YYYY-MM-DD[THH:MM[:SS]][Z], UTC)",
        t.date));
  r.date = t.date;
  return Ok{};
}

// --slice, --slice-pressure or --slice-agl (one at most) with the slice's colours and opacity.
Status parseSlice(const VolumeOptionsText& t, volume::VolumeRequest& r) {
  const int slices = int(!std::isnan(t.slice)) + int(!std::isnan(t.slicePressure)) +
                     int(!std::isnan(t.sliceAgl));
  if (slices > 1)
    return makeUsageError("--slice, --slice-pressure, --slice-agl: expected one of them");
  if (slices == 1) {
    if (!std::isnan(t.slice) && !std::isfinite(t.slice))
      return makeUsageError(fmt::format("--slice {}: expected a height in metres", t.slice));
    if (!std::isnan(t.sliceAgl) && !(std::isfinite(t.sliceAgl) && t.sliceAgl >= 0.0))
      return makeUsageError(
          fmt::format("--slice-agl {}: expected a height of 0 or more metres", t.sliceAgl));
    if (!std::isnan(t.slicePressure) && !(t.slicePressure > 0.0 && t.slicePressure <= 1100.0))
      return makeUsageError(
          fmt::format("--slice-pressure {}: expected a pressure in hPa, 0 < p <= 1100", t.slicePressure));
    volume::SliceRequest slice;
    slice.heightMeters = t.slice;
    if (!std::isnan(t.slicePressure)) slice.pressureHpa = t.slicePressure;
    if (!std::isnan(t.sliceAgl)) slice.heightMeters = t.sliceAgl, slice.aboveGround = true;
    slice.opacity = t.sliceOpacity;
    if (auto s = parseColours(t.sliceTf, "--slice-range", t.sliceRange, slice.transfer); !s)
      return s;
    r.slice = slice;
  } else if (!t.sliceTf.empty() || !t.sliceRange.empty() || t.sliceOpacity != 1.0) {
    return makeUsageError(
        "--slice-tf, --slice-range, --slice-opacity: expected --slice HEIGHT_M, --slice-agl "
        "HEIGHT_M or --slice-pressure HPA too");
  }
  return Ok{};
}

}  // namespace

Result<volume::VolumeRequest> parseVolumeOptions(const VolumeOptionsText& t) {
  volume::VolumeRequest r;
  r.variable = t.variable;
  if (auto s = parseTime(t, r); !s) return s.error();
  auto method = volume::parseMethod(t.method);
  if (!method) return method.error();
  auto format = volume::parseTextureFormat(t.format);
  if (!format) return format.error();
  r.format = format.value();
  if (auto s = parseLevelOptions(t, r); !s) return s.error();
  r.rayCast.method = method.value();
  r.rayCast.samples = t.samples;
  r.rayCast.stepVoxels = t.step;
  r.rayCast.emptySpaceSkipping = !t.noSkipping;
  r.rayCast.preintegrated = !t.noPreintegration;
  r.rayCast.earlyTermination = !t.noEarlyStop;
  r.closePoles = !t.polarGap;
  if (t.isoGiven || !t.iso.empty()) {
    auto iso = volume::parseIsoList(t.iso);
    if (!iso) return iso.error();
    r.rayCast.iso.surfaces = std::move(iso.value());
  }
  r.rayCast.iso.showVolume = !t.isoOnly;
  if (auto s = parseSlice(t, r); !s) return s.error();
  if (auto s = parseField(t, r); !s) return s.error();
  if (!t.section.empty()) {
    auto section = parseSectionRequest(t.section, t.sectionTf, t.sectionRange);
    if (!section) return section.error();
    r.section = std::move(section.value());
    r.section->opacity = t.sectionOpacity;
  } else if (!t.sectionTf.empty() || !t.sectionRange.empty() || t.sectionOpacity != 1.0) {
    return makeUsageError(
        "--section-tf, --section-range, --section-opacity: expected --section \"LON,LAT;LON,LAT\" too");
  }
  if (auto s = r.rayCast.validate(); !s) return s.error();
  if (auto range = parseRange("--range", t.range); !range)
    return range.error();
  else
    r.transfer.range = range.value();
  if (!t.extent.empty()) {
    auto v = parseNumberList("--extent", t.extent, 4, "W,S,E,N in degrees");
    if (!v) return v.error();
    auto e = geo::GeoExtent::fromDegrees((*v)[0], (*v)[1], (*v)[2], (*v)[3]);
    if (!e) return makeError("--extent: " + e.error().message);
    r.extent = e.value();
  }
  (isTransferFile(t.transfer) ? r.transfer.file : r.transfer.preset) = t.transfer;
  r.transfer.json = t.transferJson;
  return r;
}

Result<data::OpenOptions> parseOpenOptions(const std::string& gridText, bool resample) {
  data::OpenOptions o;
  o.resample = resample;
  if (gridText.empty()) return o;
  auto g = data::GridSize::parse(gridText);
  if (!g) return g.error();
  o.syntheticGrid = g.value();
  return o;
}

}  // namespace atmo::app
