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

// The configurations of a suite: --only's (@p only, parsed once), or the suite's own.
std::vector<Configuration> configurationsFor(const std::vector<Configuration>& only,
                                             const std::vector<std::string>& own) {
  if (!only.empty()) return only;
  std::vector<Configuration> out;
  for (const std::string& label : own) out.push_back(parseConfiguration(label).value());  // they parse
  return out;
}

// A field of the exploration suite besides DATA.
struct ExtraField {
  std::string tag, spec;
  volume::VolumeRequest request;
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
    out.push_back({"echam5", kEchamFile, t});
  } else {
    spdlog::warn("bench: {} is not installed (Debian package libncarg-data); exploration runs "
                 "without the real global field",
                 kEchamFile);
  }
  if (!r.katrinaFile.empty() && std::filesystem::is_regular_file(r.katrinaFile, ec)) {
    volume::VolumeRequest q;
    q.variable = "QCLOUD";
    q.time = kKatrinaStep;
    out.push_back({"katrina", r.katrinaFile, q});
  } else {
    spdlog::warn("bench: {} is missing (the source tree's tests/data/wrf); exploration runs "
                 "without the real WRF field",
                 r.katrinaFile);
  }
  return out;
}

// The exploration views of a field at --vscales (or the suite's own k).
std::vector<View> explorationViewsFor(const ProtocolRequest& cmd,
                                             const volume::VolumePlacement& placement) {
  return explorationViews(
      placement,
      cmd.exaggerations.empty() ? explorationExaggerations(cmd.quick) : cmd.exaggerations,
      cmd.quick);
}

std::string explorationName(const std::string& tag, const std::string& transfer) {
  return "explore-" + tag + "-" + transfer;
}

std::vector<std::string> explorationTransfers(const ProtocolRequest& cmd) {
  // Quick: the sharp transfer function alone, where methods differ.
  return cmd.quick ? std::vector<std::string>{"sharp"} : kExplorationTransfers;
}

// The exploration suite's workloads on one field: one per transfer function.
Status addExploration(const ProtocolRequest& cmd, const std::string& tag, const std::string& name,
                      std::shared_ptr<const volume::LoadedVolume> field,
                      const std::vector<Configuration>& configs, WorkloadFilter& filter,
                      Protocol& p) {
  const auto views = explorationViewsFor(cmd, field->placement);
  for (const std::string& tf : explorationTransfers(cmd)) {
    if (!filter.offer(explorationName(tag, tf))) continue;
    auto transfer = workloadTransfer(tf, field->transfer);
    if (!transfer) return transfer.error();
    p.workloads.push_back(
        {explorationName(tag, tf), "explore", name, field, tf, transfer.value(), views, configs});
  }
  return Ok{};
}

Status addStability(const ProtocolRequest& cmd, const std::vector<Configuration>& only,
                    WorkloadFilter& filter, Protocol& p) {
  const auto configs = configurationsFor(only, {"adaptive/0.5", "paper/128"});
  std::error_code ec;
  const bool withEcham = std::filesystem::is_regular_file(kEchamFile, ec);
  if (!withEcham)
    spdlog::warn("bench: {} is not installed (Debian package libncarg-data); the stability "
                 "suite runs without the real global field",
                 kEchamFile);
  const std::vector<StabilityField> fields = stabilityFields(withEcham);
  const std::vector<double> ks = !cmd.exaggerations.empty() ? cmd.exaggerations
                                 : cmd.quick                 ? std::vector<double>{200.0}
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

Result<Protocol> buildProtocol(const ProtocolRequest& cmd,
                               std::shared_ptr<const volume::LoadedVolume> field,
                               const volume::VolumeRequest& volume, WorkloadFilter& filter) {
  const std::vector<Configuration>& only = cmd.only;
  Protocol p;
  p.frames = cmd.frames > 0 ? cmd.frames : cmd.quick ? 3 : 10;
  p.widthPx = cmd.widthPx;
  p.heightPx = cmd.heightPx;
  p.verticalFovRadians = cmd.verticalFovRadians;
  p.referenceConvergence = !cmd.quick;
  const auto nameOf = [](const std::string& spec, const volume::LoadedVolume& v) {
    return fmt::format("{} {} {}", spec, v.variable, v.timeLabel);
  };
  // --quick: the stability suite only when asked for, at k = 200 (where the sparkles were).
  if (cmd.suite == "stability" || (cmd.suite == "all" && !cmd.quick))
    if (auto s = addStability(cmd, only, filter, p); !s) return s.error();
  if (cmd.suite == "stability") return p;
  if ((cmd.suite == "fig13" || cmd.suite == "all") && filter.offer("fig13")) {
    const auto configs = configurationsFor(only, protocolLabels(cmd.quick));
    Workload w{"fig13", "fig13", nameOf(cmd.dataSpec, *field), field, "default",
                      field->transfer, {}, configs};
    w.views = fig13Views(
        field->placement,
        cmd.distancesKm.empty() ? fig13Distances(cmd.quick) : cmd.distancesKm,
        cmd.exaggerations.empty() ? fig13Exaggerations(cmd.quick) : cmd.exaggerations);
    p.workloads.push_back(std::move(w));
  }
  if (cmd.suite == "fig13") return p;
  // Isosurfaces: the field's surface (--iso's, or workloadIso) at the exploration
  // views, drawn with the volume's own transfer function.
  const std::string isoName =
      "iso-" + std::string(cmd.dataSpec == "synthetic:isabel" ? "storm" : "data");
  if ((cmd.suite == "iso" || cmd.suite == "all") && filter.offer(isoName)) {
    const auto isoConfigs = configurationsFor(only, isoLabels(cmd.quick));
    Workload w{isoName,
                      "iso",
                      nameOf(cmd.dataSpec, *field),
                      field,
                      "default",
                      field->transfer,
                      explorationViewsFor(cmd, field->placement),
                      isoConfigs};
    w.iso = field->rayCast.iso.empty() ? workloadIso(field->variable, field->transfer)
                                       : field->rayCast.iso.surfaces;
    p.workloads.push_back(std::move(w));
  }
  if (cmd.suite == "iso") return p;
  const auto configs = configurationsFor(only, explorationLabels(cmd.quick));
  const std::string tag = cmd.dataSpec == "synthetic:isabel" ? "storm" : "data";
  if (auto s = addExploration(cmd, tag, nameOf(cmd.dataSpec, *field), field, configs, filter,
                              p);
      !s)
    return s.error();
  for (const ExtraField& extra : extraFields(cmd, volume)) {
    const auto transfers = explorationTransfers(cmd);
    if (std::none_of(transfers.begin(), transfers.end(), [&](const std::string& tf) {
          return filter.wants(explorationName(extra.tag, tf));
        })) {
      for (const std::string& tf : transfers) filter.offer(explorationName(extra.tag, tf));
      continue;  // not loaded
    }
    auto dataset = data::openDataset(extra.spec, cmd.open);
    if (!dataset) return dataset.error();
    std::shared_ptr<const data::Dataset> shared(std::move(dataset.value()));
    auto loaded = volume::loadVolume(shared, extra.request);
    if (!loaded) return loaded.error();
    const auto extraField = std::make_shared<const volume::LoadedVolume>(std::move(*loaded));
    if (auto s = addExploration(cmd, extra.tag, nameOf(extra.spec, *extraField), extraField,
                                configs, filter, p);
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
  if (withEcham) fields.insert(fields.begin(), {"echam5", kEchamFile, "", "t", "default", std::nullopt, 0.0});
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
