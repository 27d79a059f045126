#include "atmoglobe/bench/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>

namespace atmo::bench {

namespace {

std::string number(double v) { return std::isfinite(v) ? fmt::format("{:.6g}", v) : "inf"; }

// The label's rows, in run order.
std::vector<const Measurement*> rowsOf(const Results& r, const std::string& label) {
  std::vector<const Measurement*> out;
  for (const Measurement& m : r.rows)
    if (m.config.label() == label) out.push_back(&m);
  return out;
}

const Measurement* find(const Results& r, const std::string& label, double d, double k) {
  for (const Measurement& m : r.rows)
    if (m.distanceKm == d && m.exaggeration == k && m.config.label() == label) return &m;
  return nullptr;
}

// The configurations in the order they first ran.
std::vector<std::string> labelsOf(const Results& r) {
  std::vector<std::string> labels;
  for (const Measurement& m : r.rows)
    if (std::find(labels.begin(), labels.end(), m.config.label()) == labels.end())
      labels.push_back(m.config.label());
  return labels;
}

// The default against the paper's 128 samples at every view, and what it adds up to.
std::string perViewTable(const Results& r) {
  std::string md =
      "| k | distance km | paper/128 ms | adaptive/0.5 ms | time ratio (paper/adaptive) | paper "
      "RMSE | adaptive RMSE | error ratio (adaptive/paper) | adaptive max err |\n"
      "|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> timeRatios, errorRatios;
  int slower = 0, noWorse = 0;
  for (double k : r.exaggerations)
    for (double d : r.distancesKm) {
      const Measurement* p = find(r, "paper/128", d, k);
      const Measurement* a = find(r, "adaptive/0.5", d, k);
      if (!p || !a) continue;
      const double tr = p->msMedian / std::max(a->msMedian, 1e-9);
      // An error ratio means something only when both errors are measurable (above 0.01).
      const bool measurable = p->error.rmse > 0.01 && a->error.rmse > 0.01;
      const double er = a->error.rmse / std::max(p->error.rmse, 1e-12);
      timeRatios.push_back(tr);
      if (measurable) errorRatios.push_back(er);
      slower += tr < 1.0;
      noWorse += a->error.rmse <= p->error.rmse;
      md += fmt::format("| {} | {:.0f} | {:.2f} | {:.2f} | {:.2f} | {:.3f} | {:.3f} | {} | {:.0f} |\n",
                        k, d, p->msMedian, a->msMedian, tr, p->error.rmse, a->error.rmse,
                        measurable ? fmt::format("{:.2f}", er) : std::string("—"),
                        a->error.maxError);
    }
  md += fmt::format(
      "\nMedian time ratio (paper/128 ÷ adaptive/0.5): {:.2f}; median error ratio "
      "(adaptive ÷ paper): {:.2f}; views where adaptive is slower: {} of {}; adaptive RMSE at or "
      "below paper's in {} of {}.\n",
      timeRatios.empty() ? 0.0 : median(timeRatios),
      errorRatios.empty() ? 0.0 : median(errorRatios), slower, timeRatios.size(), noWorse,
      timeRatios.size());
  return md;
}

// Each pass's median over the views, per configuration.
std::string passesTable(const Results& r) {
  std::vector<std::string> names;
  std::map<std::string, std::map<std::string, std::vector<double>>> per;
  for (const Measurement& m : r.rows)
    for (const auto& [pass, ms] : m.passes) {
      if (std::find(names.begin(), names.end(), pass) == names.end()) names.push_back(pass);
      per[m.config.label()][pass].push_back(ms);
    }
  std::string md = "| configuration | " + fmt::format("{}", fmt::join(names, " | ")) + " |\n|---|";
  for (std::size_t i = 0; i < names.size(); ++i) md += "---|";
  md += "\n";
  for (const std::string& label : labelsOf(r)) {
    md += "| " + label + " |";
    for (const std::string& pass : names) {
      const auto& times = per[label][pass];
      md += times.empty() ? " — |" : fmt::format(" {:.2f} |", median(times));
    }
    md += "\n";
  }
  return md;
}

std::string baselineTable(const Results& r) {
  std::string md =
      "| k | voxels | memory (RG32F) | voxel scale | resampling time (CPU) |\n"
      "|---|---|---|---|---|\n";
  for (const Baseline& b : r.baselines)
    md += fmt::format("| {} | {}x{}x{} | {:.0f} MB | {:.2f} | {:.2f} s |\n", b.exaggeration, b.nx,
                      b.ny, b.nz, double(b.nx * b.ny * b.nz) * 8.0 / 1.0e6, b.scale, b.seconds);
  return md;
}

}  // namespace

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<ConfigurationSummary> summarize(const Results& r) {
  std::vector<ConfigurationSummary> out;
  for (const std::string& label : labelsOf(r)) {
    std::vector<double> t, e, m, s;
    for (const Measurement* row : rowsOf(r, label)) {
      t.push_back(row->msMedian);
      e.push_back(row->error.rmse);
      m.push_back(row->error.maxError);
      s.push_back(row->samplesPerPixel);
    }
    out.push_back({label, median(t), median(e), median(m), median(s), false});
  }
  for (ConfigurationSummary& a : out)
    a.onFront = std::none_of(out.begin(), out.end(), [&](const ConfigurationSummary& b) {
      return b.ms <= a.ms && b.rmse <= a.rmse && (b.ms < a.ms || b.rmse < a.rmse);
    });
  return out;
}

std::string resultsCsv(const Results& r) {
  std::string renderer = r.renderer;
  std::replace(renderer.begin(), renderer.end(), ',', ';');
  std::string csv =
      "method,setting,format,distance_km,vscale,width,height,gpu_ms_median,gpu_ms_min,"
      "gpu_ms_max,covered_pixels,samples_per_pixel,rmse,max_err,psnr,renderer,configuration\n";
  for (const Measurement& m : r.rows)
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{}\n",
                       m.config.methodColumn(), number(m.setting), volume::toString(m.config.format),
                       number(m.distanceKm), number(m.exaggeration), m.widthPx, m.heightPx,
                       number(m.msMedian), number(m.msMin), number(m.msMax), m.coveredPixels,
                       number(m.samplesPerPixel), number(m.error.rmse), number(m.error.maxError),
                       number(m.error.psnr), renderer, m.config.label());
  return csv;
}

std::string passesCsv(const Results& r) {
  std::string csv = "configuration,distance_km,vscale,pass,gpu_ms_median\n";
  for (const Measurement& m : r.rows)
    for (const auto& [pass, ms] : m.passes)
      csv += fmt::format("{},{},{},{},{}\n", m.config.label(), number(m.distanceKm),
                         number(m.exaggeration), pass, number(ms));
  return csv;
}

std::string paretoCsv(const std::vector<ConfigurationSummary>& summaries, bool frontOnly) {
  // Sorted by time, so that the front's rows, in order, are the front's line.
  std::vector<ConfigurationSummary> sorted = summaries;
  std::stable_sort(sorted.begin(), sorted.end(),
                   [](const auto& a, const auto& b) { return a.ms < b.ms; });
  std::string csv = "configuration,gpu_ms_median,rmse_median,on_front\n";
  for (const ConfigurationSummary& s : sorted)
    if (s.onFront || !frontOnly)
      csv += fmt::format("{},{},{},{}\n", s.label, number(s.ms), number(s.rmse), s.onFront ? 1 : 0);
  return csv;
}

std::string summaryMarkdown(const Results& r, const std::vector<ConfigurationSummary>& summaries) {
  std::string md = fmt::format(
      "# Benchmark summary\n\nRenderer: {} ({}). Image {}x{}, data {} {} ({}x{}x{}), {} frames "
      "per measurement after 2 warm-up frames. Time is the GPU time of all passes from timer "
      "queries; error is against the CPU double-precision reference at the same size, in 8-bit "
      "units.\n\n",
      r.renderer, r.version, r.rows.empty() ? 0 : r.rows.front().widthPx,
      r.rows.empty() ? 0 : r.rows.front().heightPx, r.variable, r.timeLabel, r.nx, r.ny, r.nz,
      r.frames);
  md += perViewTable(r);
  md += "\n## Every configuration (median over views)\n\n| configuration | GPU ms | RMSE | max err "
        "| samples/pixel | Pareto |\n|---|---|---|---|---|---|\n";
  for (const ConfigurationSummary& s : summaries)
    md += fmt::format("| {} | {:.2f} | {:.3f} | {:.0f} | {:.1f} | {} |\n", s.label, s.ms, s.rmse,
                      s.maxErr, s.samplesPerPixel, s.onFront ? "on the front" : "");
  md += "\n## Where the time goes: each pass, median over the views (GPU ms)\n\n" + passesTable(r);
  md += "\n## The Cartesian-resampling baseline\n\nThe spherical grid resampled into a box (east, "
        "north, up at the extent's centre) with voxels the size of the data's cells there "
        "(scale 1; grown where the box would exceed 2^26 voxels), ray-cast with half-voxel "
        "steps. It is resampled again for every k.\n\n" +
        baselineTable(r);
  md += fmt::format(
      "\nThe spherical volume texture itself: {}x{}x{}, {:.0f} MB as RG32F, for every k.\n", r.nx,
      r.ny, r.nz, double(r.nx * r.ny * r.nz) * 8.0 / 1.0e6);
  return md;
}

std::string fpsCsv(const Results& r) {
  std::vector<std::string> columns;
  for (double k : r.exaggerations)
    for (const char* label : {"adaptive/0.5", "paper/128"})
      columns.push_back(fmt::format("{} k={}", label, k));
  std::string csv = "distance_km," + fmt::format("{}", fmt::join(columns, ",")) + "\n";
  for (double d : r.distancesKm) {
    csv += number(d);
    for (double k : r.exaggerations)
      for (const char* label : {"adaptive/0.5", "paper/128"}) {
        const Measurement* m = find(r, label, d, k);
        csv += m ? "," + number(1000.0 / std::max(m->msMedian, 1e-9)) : ",";
      }
    csv += "\n";
  }
  return csv;
}

std::string gnuplotScript(const std::filesystem::path& folder, const Results& r) {
  const std::string dir = folder.string();
  std::string gp = fmt::format(
      "set datafile separator ','\nset datafile columnheaders\nset terminal pngcairo size 900,600\n"
      "set key outside noautotitle\nset termoption noenhanced\n"
      "set output '{0}/fps_vs_distance.png'\nset xlabel 'distance (km)'\n"
      "set ylabel 'frames per second (GPU time)'\n"
      "set title 'adaptive/0.5 (solid) and paper/128 (dashed), one curve per exaggeration'\nplot ",
      dir);
  for (std::size_t i = 0; i < r.exaggerations.size(); ++i) {
    const double k = r.exaggerations[i];
    gp += fmt::format(
        "{0}'{1}/fps.csv' using 'distance_km':'adaptive/0.5 k={2}' with linespoints lw 2 lt {3} "
        "pt 7 ps 0.6 title 'k={2} adaptive', '{1}/fps.csv' using 'distance_km':'paper/128 k={2}' "
        "with linespoints lw 2 lt {3} dt 2 pt 6 ps 0.6 title 'k={2} paper'",
        i ? ", " : "", dir, k, i + 1);
  }
  gp += fmt::format(
      "\nset output '{0}/error_vs_time.png'\nset xlabel 'GPU ms per frame'\n"
      "set ylabel 'RMSE (8-bit units)'\nset logscale x\nset title 'error against time, every view'\n"
      "plot '{0}/results.csv' using (strcol('method') eq 'paper' ? column('gpu_ms_median') : NaN)"
      ":'rmse' with points title 'paper', '{0}/results.csv' using (strcol('method') eq "
      "'adaptive' && strcol('format') eq 'r32f' ? column('gpu_ms_median') : NaN):'rmse' with "
      "points title 'adaptive (r32f)', '{0}/results.csv' using (strcol('method') eq "
      "'adaptive-noskip' ? column('gpu_ms_median') : NaN):'rmse' with points title 'adaptive, no "
      "skipping'\n"
      "set output '{0}/pareto.png'\nset title 'median over views: the Pareto front of time and "
      "error'\nset key inside top right\nset logscale y\n"
      "plot '{0}/pareto_front.csv' using 'gpu_ms_median':'rmse_median' with linespoints lw 2 pt 7 "
      "title 'Pareto front', '{0}/pareto.csv' using 'gpu_ms_median':'rmse_median':'configuration' "
      "with labels offset 0,1 font ',9', '{0}/pareto.csv' using 'gpu_ms_median':'rmse_median' "
      "with points pt 6 ps 1.5 title 'configurations'\n",
      dir);
  return gp;
}

}  // namespace atmo::bench
