#include "atmoglobe/bench/protocol.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <filesystem>
#include <memory>

#include "atmoglobe/geo/earth.hpp"

namespace atmo::bench {

namespace {

// The real WRF run of the exploration suite: Hurricane Katrina's moving Mercator nest, cloud
// water at its last step (the eyewall, cut by the file's corner; docs/DATA.md).
constexpr double kKatrinaStep = 3.0;
// The Lambert WRF run beside it (the Tibetan Plateau; water vapour at step 0).
constexpr const char* kLambertFile = "lambert_d01_cropped.nc";

// The configurations of a suite: --only's (@p only, parsed once), or the suite's own.
std::vector<Configuration> configurationsFor(const std::vector<Configuration>& only,
                                             const std::vector<std::string>& own) {
  if (!only.empty()) return only;
  std::vector<Configuration> out;
  for (const std::string& label : own)
    out.push_back(parseConfiguration(label).value());  // they parse
  return out;
}

// A field of the exploration suite besides DATA; `resampled`: served with --resample and
// measured against the file's own grid (its reference draws that).
struct ExtraField {
  std::string tag, spec;
  volume::VolumeRequest request;
  bool resampled = false;
};

// With the default DATA, exploration also runs on the storm with grid-scale detail, on the
// ECHAM5 file (where it is installed) and on the Katrina WRF file (in the source tree); with
// another DATA, on that alone.
std::vector<ExtraField> extraFields(const ProtocolRequest& r, const volume::VolumeRequest& volume) {
  std::vector<ExtraField> out;
  if (r.quick || r.dataSpec != "synthetic:isabel") return out;
  out.push_back({"detail", "synthetic:isabel:detail", volume});
  std::error_code ec;
  if (std::filesystem::is_regular_file(kEchamFile, ec)) {
    volume::VolumeRequest t;
    t.variable = "t";
    t.transfer.preset = kEchamPreset;
    t.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
    out.push_back({"echam5", kEchamFile, t});
  } else {
    spdlog::warn(
        "bench: {} is not installed (Debian package libncarg-data); exploration runs "
        "without the real global field",
        kEchamFile);
  }
  if (!r.katrinaFile.empty() && std::filesystem::is_regular_file(r.katrinaFile, ec)) {
    volume::VolumeRequest q;
    q.variable = "QCLOUD";
    q.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
    q.time = kKatrinaStep;
    out.push_back({"katrina", r.katrinaFile, q});
    // WRF's levels in their columns (and its Lambert lattice) against --resample's fixed
    // heights (and lon/lat), each against the file's own grid: what sampling as the model
    // wrote it costs and saves (docs/BENCHMARKS.md).
    out.push_back({"katrina-resampled", r.katrinaFile, q, true});
    const std::string lambert =
        (std::filesystem::path(r.katrinaFile).parent_path() / kLambertFile).string();
    if (std::filesystem::is_regular_file(lambert, ec)) {
      volume::VolumeRequest v;
      v.variable = "QVAPOR";
      v.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
      out.push_back({"lambert", lambert, v});
      out.push_back({"lambert-resampled", lambert, v, true});
    }
  } else {
    spdlog::warn(
        "bench: {} is missing (the source tree's tests/data/wrf); exploration runs "
        "without the real WRF field",
        r.katrinaFile);
  }
  return out;
}

// The exploration views of a field at --vscales (or the suite's own k).
std::vector<View> explorationViewsFor(const ProtocolRequest& asked,
                                      const volume::VolumePlacement& placement) {
  return explorationViews(
      placement,
      asked.exaggerations.empty() ? explorationExaggerations(asked.quick) : asked.exaggerations,
      asked.quick);
}

std::string explorationName(const std::string& tag, const std::string& transfer) {
  return "explore-" + tag + "-" + transfer;
}

std::vector<std::string> explorationTransfers(const ProtocolRequest& asked) {
  // Quick: the sharp transfer function alone, where methods differ.
  return asked.quick ? std::vector<std::string>{"sharp"} : kExplorationTransfers;
}

// The exploration suite's workloads on one field: one per transfer function.
// With @p truth, @p field is served resampled from it: the views, the transfer function and
// the reference are the truth's.
Status addExploration(const ProtocolRequest& asked, const std::string& tag, const std::string& name,
                      std::shared_ptr<const volume::LoadedVolume> field,
                      const std::vector<Configuration>& configs, WorkloadFilter& filter,
                      Protocol& p,
                      std::shared_ptr<const volume::LoadedVolume> truth = nullptr) {
  const volume::LoadedVolume& own = truth ? *truth : *field;
  const auto views = explorationViewsFor(asked, own.placement);
  for (const std::string& tf : explorationTransfers(asked)) {
    if (!filter.offer(explorationName(tag, tf))) continue;
    auto transfer = workloadTransfer(tf, own.transfer);
    if (!transfer) return transfer.error();
    Workload w{explorationName(tag, tf), "explore", name, field, tf, transfer.value(), views,
               configs};
    w.truth = truth;
    p.workloads.push_back(std::move(w));
  }
  return Ok{};
}

// An extra field loaded as asked (with --resample where it is `resampled`).
Result<std::shared_ptr<const volume::LoadedVolume>> loadExtra(const ProtocolRequest& asked,
                                                              const ExtraField& extra,
                                                              bool resample) {
  data::OpenOptions open = asked.open;
  open.resample = resample;
  auto dataset = data::openDataset(extra.spec, open);
  if (!dataset) return dataset.error();
  std::shared_ptr<const data::Dataset> shared(std::move(dataset.value()));
  auto loaded = volume::loadVolume(shared, extra.request);
  if (!loaded) return loaded.error();
  return std::shared_ptr<const volume::LoadedVolume>(
      std::make_shared<const volume::LoadedVolume>(std::move(*loaded)));
}

Status addStability(const ProtocolRequest& asked, const std::vector<Configuration>& only,
                    WorkloadFilter& filter, Protocol& p) {
  const auto configs = configurationsFor(only, {"adaptive/0.5", "paper/128"});
  std::error_code ec;
  const bool withEcham = std::filesystem::is_regular_file(kEchamFile, ec);
  if (!withEcham)
    spdlog::warn(
        "bench: {} is not installed (Debian package libncarg-data); the stability "
        "suite runs without the real global field",
        kEchamFile);
  const std::vector<StabilityField> fields = stabilityFields(withEcham);
  const std::vector<double> ks = !asked.exaggerations.empty() ? asked.exaggerations
                                 : asked.quick                ? std::vector<double>{200.0}
                                                              : stabilityExaggerations();
  for (const StabilityField& f : fields) {
    if (!filter.offer("stability-" + f.tag)) continue;
    data::OpenOptions open;
    if (!f.grid.empty()) open.syntheticGrid = data::GridSize::parse(f.grid).value();
    auto dataset = data::openDataset(f.spec, open);
    if (!dataset) return dataset.error();
    std::shared_ptr<const data::Dataset> shared(std::move(dataset.value()));
    volume::VolumeRequest request;
    request.variable = f.variable;
    request.transfer.defaultRange = volume::TransferRequest::Default::WholeRange;
    if (f.spec == kEchamFile) request.transfer.preset = kEchamPreset;
    request.time = f.time;
    request.extent = f.extent;
    auto loaded = volume::loadVolume(shared, request);
    if (!loaded) return loaded.error();
    const auto field = std::make_shared<const volume::LoadedVolume>(std::move(*loaded));
    auto transfer = workloadTransfer(f.transfer, field->transfer);
    if (!transfer) return transfer.error();
    Workload w{"stability-" + f.tag,
               "stability",
               fmt::format("{}{} {} {}", f.spec, f.grid.empty() ? "" : " " + f.grid,
                           field->variable, field->timeLabel),
               field,
               f.transfer,
               transfer.value(),
               stabilityViews(field->placement, ks),
               configs};
    w.referenceStepVoxels = kStabilityReferenceStepVoxels;
    p.workloads.push_back(std::move(w));
  }
  return Ok{};
}

}  // namespace

Result<Protocol> buildProtocol(const ProtocolRequest& asked,
                               std::shared_ptr<const volume::LoadedVolume> field,
                               const volume::VolumeRequest& volume, WorkloadFilter& filter) {
  Protocol p;
  p.frames = asked.frames > 0 ? asked.frames : asked.quick ? 3 : 10;
  p.widthPx = asked.widthPx;
  p.heightPx = asked.heightPx;
  p.verticalFovRadians = asked.verticalFovRadians;
  p.referenceConvergence = !asked.quick;
  const auto nameOf = [](const std::string& spec, const volume::LoadedVolume& v) {
    return fmt::format("{} {} {}", spec, v.variable, v.timeLabel);
  };
  // --quick: the stability suite only when asked for, at k = 200 (where the sparkles were).
  if (asked.suite == "stability" || (asked.suite == "all" && !asked.quick))
    if (auto s = addStability(asked, asked.only, filter, p); !s) return s.error();
  if (asked.suite == "stability") return p;
  if ((asked.suite == "fig13" || asked.suite == "all") && filter.offer("fig13")) {
    const auto configs = configurationsFor(asked.only, protocolLabels(asked.quick));
    Workload w{"fig13", "fig13", nameOf(asked.dataSpec, *field), field, "default", field->transfer,
               {},      configs};
    w.views = fig13Views(
        field->placement,
        asked.distancesKm.empty() ? fig13Distances(asked.quick) : asked.distancesKm,
        asked.exaggerations.empty() ? fig13Exaggerations(asked.quick) : asked.exaggerations);
    p.workloads.push_back(std::move(w));
  }
  if (asked.suite == "fig13") return p;
  // Isosurfaces: the field's surface (--iso's, or workloadIso) at the exploration
  // views, drawn with the volume's own transfer function.
  const std::string isoName =
      "iso-" + std::string(asked.dataSpec == "synthetic:isabel" ? "storm" : "data");
  if ((asked.suite == "iso" || asked.suite == "all") && filter.offer(isoName)) {
    const auto isoConfigs = configurationsFor(asked.only, isoLabels(asked.quick));
    Workload w{isoName,
               "iso",
               nameOf(asked.dataSpec, *field),
               field,
               "default",
               field->transfer,
               explorationViewsFor(asked, field->placement),
               isoConfigs};
    w.iso = field->rayCast.iso.empty() ? workloadIso(field->variable, field->transfer)
                                       : field->rayCast.iso.surfaces;
    p.workloads.push_back(std::move(w));
  }
  if (asked.suite == "iso") return p;
  const auto configs = configurationsFor(asked.only, explorationLabels(asked.quick));
  const std::string tag = asked.dataSpec == "synthetic:isabel" ? "storm" : "data";
  if (auto s =
          addExploration(asked, tag, nameOf(asked.dataSpec, *field), field, configs, filter, p);
      !s)
    return s.error();
  for (const ExtraField& extra : extraFields(asked, volume)) {
    const auto transfers = explorationTransfers(asked);
    if (std::none_of(transfers.begin(), transfers.end(), [&](const std::string& tf) {
          return filter.wants(explorationName(extra.tag, tf));
        })) {
      for (const std::string& tf : transfers) filter.offer(explorationName(extra.tag, tf));
      continue;  // not loaded
    }
    auto extraField = loadExtra(asked, extra, extra.resampled);
    if (!extraField) return extraField.error();
    std::shared_ptr<const volume::LoadedVolume> truth;
    if (extra.resampled) {
      auto own = loadExtra(asked, extra, false);
      if (!own) return own.error();
      truth = own.value();
    }
    const std::string name =
        nameOf(extra.spec, *extraField.value()) + (extra.resampled ? " --resample" : "");
    if (auto s = addExploration(asked, extra.tag, name, extraField.value(), configs, filter, p,
                                truth);
        !s)
      return s.error();
  }
  return p;
}

std::vector<StabilityField> stabilityFields(bool withEcham) {
  std::vector<StabilityField> fields = {
      {"global", "synthetic:isabel", "72x36x12", "QVAPOR", "strong",
       geo::GeoExtent::fromDegrees(-180, -90, 180, 90).value(), 23.0},
      {"storm-over-pole", "synthetic:isabel", "96x96x32", "QCLOUD", "strong",
       geo::GeoExtent::fromDegrees(-180, 72, 180, 90).value(), 23.0}};
  if (withEcham)
    fields.insert(fields.begin(), {"echam5", kEchamFile, "", "t", "default", std::nullopt, 0.0});
  return fields;
}

bool WorkloadFilter::wants(const std::string& name) const {
  return asked.empty() || std::find(asked.begin(), asked.end(), name) != asked.end();
}

bool WorkloadFilter::offer(const std::string& name) {
  offered.push_back(name);
  return wants(name);
}

Status WorkloadFilter::check(const std::string& suite) const {
  for (const std::string& name : asked)
    if (std::find(offered.begin(), offered.end(), name) == offered.end()) {
      std::string names;
      for (const std::string& n : offered) names += (names.empty() ? "" : ", ") + n;
      return makeUsageError("--workloads: no workload '" + name + "' in --suite " + suite +
                            " (expected one of: " + names + ")");
    }
  return Ok{};
}

}  // namespace atmo::bench
