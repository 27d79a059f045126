#include "atmoglobe/bench/report.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <ranges>

namespace atmo::bench {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr const char* kDefault = "adaptive/0.5";
constexpr const char* kPaper = "paper/128";

std::string number(double v) {
  if (std::isnan(v)) return "nan";
  return std::isfinite(v) ? fmt::format("{:.6g}", v) : "inf";
}
// A table cell: the value to @p digits decimals, or a dash where there is none.
std::string cell(double v, int digits) {
  return std::isfinite(v) ? fmt::format("{:.{}f}", v, digits) : std::string("—");
}

// The workload's rows of a label, in run order.
std::vector<const Measurement*> rowsOf(const Results& r, const std::string& workload,
                                       const std::string& label) {
  std::vector<const Measurement*> out;
  for (const Measurement& m : r.rows)
    if (m.workload == workload && m.config.label() == label) out.push_back(&m);
  return out;
}

const Measurement* find(const Results& r, const std::string& label, std::size_t view) {
  for (const Measurement& m : r.rows)
    if (m.viewIndex == view && m.config.label() == label) return &m;
  return nullptr;
}

// The workload's configurations in the order they first ran.
std::vector<std::string> labelsOf(const Results& r, const std::string& workload) {
  std::vector<std::string> labels;
  for (const Measurement& m : r.rows)
    if (m.workload == workload &&
        std::find(labels.begin(), labels.end(), m.config.label()) == labels.end())
      labels.push_back(m.config.label());
  return labels;
}

// The workload's views: the first row of each, in run order.
std::vector<const Measurement*> viewsOf(const Results& r, const std::string& workload) {
  std::vector<const Measurement*> out;
  for (const Measurement& m : r.rows)
    if (m.workload == workload && (out.empty() || out.back()->viewIndex != m.viewIndex))
      out.push_back(&m);
  return out;
}

double medianOrNaN(const std::vector<double>& v) { return v.empty() ? kNaN : median(v); }
double worst(const std::vector<double>& v) {
  return v.empty() ? kNaN : *std::max_element(v.begin(), v.end());
}

// The default against the paper's 128 samples at every view of a workload, and what it adds
// up to.
std::string perViewTable(const Results& r, const std::string& workload) {
  std::string md =
      "| k | view | paper/128 ms | adaptive/0.5 ms | time ratio (paper/adaptive) | covered | "
      "paper RMSE covered | adaptive RMSE covered | error ratio (adaptive/paper) | paper p99 "
      "| adaptive p99 | paper max | adaptive max |\n"
      "|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  std::vector<double> timeRatios, errorRatios;
  int slower = 0, noWorse = 0, thin = 0;
  for (const Measurement* view : viewsOf(r, workload)) {
    const Measurement* p = find(r, kPaper, view->viewIndex);
    const Measurement* a = find(r, kDefault, view->viewIndex);
    if (!p || !a) continue;
    const double tr = p->msMedian / std::max(a->msMedian, 1e-9);
    timeRatios.push_back(tr);
    slower += tr < 1.0;
    const bool enough = p->error.enoughCoverage();
    thin += !enough;
    // An error ratio means something only when both errors are measurable (above 0.01).
    const bool measurable = enough && p->error.rmseCovered > 0.01 && a->error.rmseCovered > 0.01;
    const double er = a->error.rmseCovered / std::max(p->error.rmseCovered, 1e-12);
    if (measurable) errorRatios.push_back(er);
    if (enough) noWorse += a->error.rmseCovered <= p->error.rmseCovered;
    md += fmt::format(
        "| {} | {} | {:.2f} | {:.2f} | {:.2f} | {} | {} | {} | {} | {} | {} | {:.0f} | {:.0f} |\n",
        a->exaggeration, a->view, p->msMedian, a->msMedian, tr,
        enough ? fmt::format("{:.1f} %", 100.0 * p->error.coveredFraction)
               : fmt::format("too few ({} px)", p->error.coveredPixels),
        enough ? cell(p->error.rmseCovered, 3) : "—", enough ? cell(a->error.rmseCovered, 3) : "—",
        measurable ? cell(er, 2) : "—", enough ? cell(p->error.p99Covered, 0) : "—",
        enough ? cell(a->error.p99Covered, 0) : "—", p->error.maxError, a->error.maxError);
  }
  if (timeRatios.empty()) return "";
  md += fmt::format(
      "\nMedian time ratio (paper/128 ÷ adaptive/0.5): {:.2f} (worst {:.2f}); median error "
      "ratio over the covered pixels (adaptive ÷ paper): {}; views where adaptive is slower: {} "
      "of {}; adaptive rmse_covered at or below paper's in {} of {} views with enough covered "
      "pixels{}.\n",
      median(timeRatios), *std::min_element(timeRatios.begin(), timeRatios.end()),
      errorRatios.empty() ? std::string("—") : cell(median(errorRatios), 2), slower,
      timeRatios.size(), noWorse, timeRatios.size() - std::size_t(thin),
      thin ? fmt::format(" ({} views covered fewer than {} pixels: their covered errors mean "
                         "little and are left out)",
                         thin, reference::kMinCoveredPixels)
           : std::string());
  return md;
}

// Each pass's median over the workload's views, per configuration.
std::string passesTable(const Results& r, const std::string& workload) {
  std::vector<std::string> names;
  std::map<std::string, std::map<std::string, std::vector<double>>> per;
  for (const Measurement& m : r.rows)
    if (m.workload == workload)
      for (const auto& [pass, ms] : m.passes) {
        if (std::find(names.begin(), names.end(), pass) == names.end()) names.push_back(pass);
        per[m.config.label()][pass].push_back(ms);
      }
  std::string md = "| configuration | " + fmt::format("{}", fmt::join(names, " | ")) + " |\n|---|";
  for (std::size_t i = 0; i < names.size(); ++i) md += "---|";
  md += "\n";
  for (const std::string& label : labelsOf(r, workload)) {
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
      "| workload | k | voxels | memory (RG32F) | voxel scale | resampling time (CPU) |\n"
      "|---|---|---|---|---|---|\n";
  for (const Baseline& b : r.baselines)
    md += fmt::format("| {} | {} | {}x{}x{} | {:.0f} MB | {:.2f} | {:.2f} s |\n", b.workload,
                      b.exaggeration, b.nx, b.ny, b.nz, double(b.nx * b.ny * b.nz) * 8.0 / 1.0e6,
                      b.scale, b.seconds);
  return md;
}

std::string configurationTable(const std::vector<ConfigurationSummary>& summaries,
                               const std::string& workload) {
  std::string md =
      "| configuration | GPU ms (median) | GPU ms (worst) | RMSE covered (median) | RMSE "
      "covered (worst) | p99 (median) | p99 (worst) | max err (worst) | RMSE picture | "
      "samples/pixel | Pareto |\n|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const ConfigurationSummary& s : summaries)
    if (s.workload == workload)
      md += fmt::format(
          "| {} | {:.2f} | {:.2f} | {} | {} | {} | {} | {:.0f} | {:.3f} | {:.1f} | {} |\n", s.label,
          s.ms, s.msWorst, cell(s.rmseCovered, 3), cell(s.rmseCoveredWorst, 3), cell(s.p99, 0),
          cell(s.p99Worst, 0), s.maxErrWorst, s.rmse, s.samplesPerPixel,
          s.onFront ? "on the front" : "");
  return md;
}

// Where the default and the others sit on paper's curve.
std::string standingTable(const std::vector<ConfigurationSummary>& workload) {
  std::string md;
  for (const ConfigurationSummary& s : workload) {
    if (s.config.method == volume::Method::Paper || s.config.cartesian) continue;
    const Standing st = standingOnPaperCurve(workload, s);
    if (std::isnan(st.timeRatio) && std::isnan(st.errorRatio)) continue;
    md += fmt::format("| {} | {}{} | {}{} |\n", s.label, st.timeNote, cell(st.timeRatio, 2),
                      st.errorNote, cell(st.errorRatio, 2));
  }
  if (md.empty()) return "";
  return "| configuration | at its own error, paper needs this × its time | at its own time, "
         "paper has this × its error |\n|---|---|---|\n" +
         md;
}

// The headline sentence of a workload: the default on paper's curve.
std::string headline(const std::vector<ConfigurationSummary>& workload) {
  const auto d = std::find_if(workload.begin(), workload.end(),
                              [](const auto& s) { return s.label == kDefault; });
  const auto p = std::find_if(workload.begin(), workload.end(),
                              [](const auto& s) { return s.label == kPaper; });
  if (d == workload.end() || p == workload.end()) return "";
  const double speedup = p->ms / std::max(d->ms, 1e-9);
  std::string line = fmt::format(
      "**The default (adaptive/0.5) against paper/128, medians over the views:** {} ({:.2f} "
      "against {:.2f} GPU ms) at {} {} against {}",
      speedup >= 1.0 ? fmt::format("{:.2f}× faster", speedup)
                     : fmt::format("{:.2f}× slower", 1.0 / speedup),
      d->ms, p->ms, d->errorName(), cell(d->error(), 3), cell(p->error(), 3));
  const Standing st = standingOnPaperCurve(workload, *d);
  if (std::isfinite(st.timeRatio))
    line += fmt::format("; at the default's error paper needs {}{:.2f}× its time", st.timeNote,
                        st.timeRatio);
  if (std::isfinite(st.errorRatio))
    line += fmt::format("; at the default's time paper has {}{:.2f}× its error", st.errorNote,
                        st.errorRatio);
  return line + ".\n";
}

// The curves a configuration belongs to: paper's samples, or the adaptive method's steps in
// r32f with every switch at its default; anything else is neither curve.
enum class Family { Paper = 0, Adaptive = 1, Other = 2 };
Family familyOf(const Configuration& c) {
  if (c.cartesian) return Family::Other;
  if (c.method == volume::Method::Paper) return Family::Paper;
  Configuration plain;
  plain.setting = c.setting;
  return c == plain ? Family::Adaptive : Family::Other;
}

// Log of an error or a time, bounded away from 0 (an error of 0 is exact, not −∞).
double logOf(double v) { return std::log(std::max(v, 1e-6)); }

}  // namespace

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

std::vector<ConfigurationSummary> summarize(const Results& r) {
  std::vector<ConfigurationSummary> out;
  for (const WorkloadInfo& w : r.workloads) {
    const std::size_t first = out.size();
    for (const std::string& label : labelsOf(r, w.name)) {
      std::vector<double> t, e, m, s, ec, p99;
      for (const Measurement* row : rowsOf(r, w.name, label)) {
        t.push_back(row->msMedian);
        e.push_back(row->error.rmse);
        m.push_back(row->error.maxError);
        s.push_back(row->samplesPerPixel);
        if (row->error.enoughCoverage()) {
          ec.push_back(row->error.rmseCovered);
          p99.push_back(row->error.p99Covered);
        }
      }
      ConfigurationSummary c;
      c.workload = w.name;
      c.label = label;
      c.config = rowsOf(r, w.name, label).front()->config;
      c.ms = median(t);
      c.msWorst = worst(t);
      c.rmse = median(e);
      c.maxErr = median(m);
      c.maxErrWorst = worst(m);
      c.samplesPerPixel = median(s);
      c.rmseCovered = medianOrNaN(ec);
      c.rmseCoveredWorst = worst(ec);
      c.p99 = medianOrNaN(p99);
      c.p99Worst = worst(p99);
      c.views = t.size();
      c.coveredViews = ec.size();
      out.push_back(c);
    }
    // The front within the workload, on the error every configuration there has.
    const auto mine = [&] {
      return std::ranges::subrange(out.begin() + std::ptrdiff_t(first), out.end());
    };
    const bool covered = std::ranges::all_of(
        mine(), [](const auto& c) { return c.views > 0 && c.coveredViews == c.views; });
    for (ConfigurationSummary& c : mine()) c.covered = covered;
    for (ConfigurationSummary& a : mine())
      a.onFront = std::ranges::none_of(mine(), [&](const ConfigurationSummary& b) {
        return b.ms <= a.ms && b.error() <= a.error() && (b.ms < a.ms || b.error() < a.error());
      });
  }
  return out;
}

Standing standingOnPaperCurve(const std::vector<ConfigurationSummary>& workload,
                              const ConfigurationSummary& c) {
  struct Point {
    double samples, logMs, logErr;
  };
  std::vector<Point> curve;
  for (const ConfigurationSummary& s : workload)
    if (s.workload == c.workload && familyOf(s.config) == Family::Paper && std::isfinite(s.error()))
      curve.push_back({s.config.setting, logOf(s.ms), logOf(s.error())});
  Standing st{kNaN, kNaN, "", ""};
  if (curve.size() < 2 || !std::isfinite(c.error())) return st;
  std::sort(curve.begin(), curve.end(), [](auto& a, auto& b) { return a.samples < b.samples; });
  const double logMs = logOf(c.ms), logErr = logOf(c.error());
  // Paper's time at c's error: along the curve from few samples to many, the first segment
  // whose errors bracket c's; beyond the ends, the end's value with "at least"/"at most".
  for (std::size_t i = 0; i + 1 < curve.size() && std::isnan(st.timeRatio); ++i) {
    const Point &a = curve[i], &b = curve[i + 1];
    if ((a.logErr - logErr) * (b.logErr - logErr) <= 0.0 && a.logErr != b.logErr) {
      const double f = (logErr - a.logErr) / (b.logErr - a.logErr);
      st.timeRatio = std::exp(a.logMs + f * (b.logMs - a.logMs) - logMs);
    }
  }
  if (std::isnan(st.timeRatio)) {
    const bool moreAccurate =
        std::all_of(curve.begin(), curve.end(), [&](const Point& p) { return p.logErr > logErr; });
    const bool lessAccurate =
        std::all_of(curve.begin(), curve.end(), [&](const Point& p) { return p.logErr < logErr; });
    if (moreAccurate) {
      st.timeRatio = std::exp(curve.back().logMs - logMs);
      st.timeNote = "at least ";
    } else if (lessAccurate) {
      st.timeRatio = std::exp(curve.front().logMs - logMs);
      st.timeNote = "at most ";
    }
  }
  // Paper's error at c's time, along the curve by time.
  std::sort(curve.begin(), curve.end(), [](auto& a, auto& b) { return a.logMs < b.logMs; });
  if (logMs < curve.front().logMs) {
    st.errorRatio = std::exp(curve.front().logErr - logErr);
    st.errorNote = "at least ";
  } else if (logMs > curve.back().logMs) {
    st.errorRatio = std::exp(curve.back().logErr - logErr);
    st.errorNote = "at most ";
  } else {
    for (std::size_t i = 0; i + 1 < curve.size(); ++i) {
      const Point &a = curve[i], &b = curve[i + 1];
      if (logMs >= a.logMs && logMs <= b.logMs) {
        const double f = b.logMs > a.logMs ? (logMs - a.logMs) / (b.logMs - a.logMs) : 0.0;
        st.errorRatio = std::exp(a.logErr + f * (b.logErr - a.logErr) - logErr);
        break;
      }
    }
  }
  return st;
}

std::string resultsCsv(const Results& r) {
  std::string renderer = r.renderer;
  std::replace(renderer.begin(), renderer.end(), ',', ';');
  const auto field = [](std::string s) {
    std::replace(s.begin(), s.end(), ',', ';');
    return s;
  };
  std::string csv =
      "method,setting,format,distance_km,vscale,width,height,gpu_ms_median,gpu_ms_min,"
      "gpu_ms_max,covered_pixels,samples_per_pixel,rmse,max_err,psnr,renderer,configuration,"
      "suite,workload,view,heading_deg,pitch_deg,rmse_covered,p99_err,max_err_covered,"
      "covered_fraction,covered_enough\n";
  for (const Measurement& m : r.rows) {
    const reference::ImageError& e = m.error;
    csv +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},{},", m.config.methodColumn(),
                    number(m.setting), volume::toString(m.config.format), number(m.distanceKm),
                    number(m.exaggeration), m.widthPx, m.heightPx, number(m.msMedian),
                    number(m.msMin), number(m.msMax), m.coveredPixels, number(m.samplesPerPixel),
                    number(e.rmse), number(e.maxError), number(e.psnr), renderer, m.config.label());
    csv += fmt::format("{},{},{},{},{},{},{},{},{},{}\n", m.suite, field(m.workload), field(m.view),
                       number(m.headingDeg), number(m.pitchDeg), number(e.rmseCovered),
                       number(e.p99Covered), number(e.maxCovered), number(e.coveredFraction),
                       e.enoughCoverage() ? 1 : 0);
  }
  return csv;
}

std::string passesCsv(const Results& r) {
  std::string csv = "configuration,distance_km,vscale,pass,gpu_ms_median,workload,view\n";
  for (const Measurement& m : r.rows)
    for (const auto& [pass, ms] : m.passes)
      csv += fmt::format("{},{},{},{},{},{},{}\n", m.config.label(), number(m.distanceKm),
                         number(m.exaggeration), pass, number(ms), m.workload, m.view);
  return csv;
}

std::string paretoCsv(const std::vector<ConfigurationSummary>& summaries, bool frontOnly) {
  // By workload (in run order), then time: the front's rows, in order, are the front's line.
  std::vector<std::string> order;
  for (const auto& s : summaries)
    if (std::find(order.begin(), order.end(), s.workload) == order.end())
      order.push_back(s.workload);
  const auto rank = [&](const std::string& w) {
    return std::find(order.begin(), order.end(), w) - order.begin();
  };
  std::vector<ConfigurationSummary> sorted = summaries;
  std::stable_sort(sorted.begin(), sorted.end(), [&](const auto& a, const auto& b) {
    return rank(a.workload) != rank(b.workload) ? rank(a.workload) < rank(b.workload) : a.ms < b.ms;
  });
  std::string csv =
      "configuration,gpu_ms_median,rmse_median,on_front,workload,rmse_covered_median,"
      "p99_err_median,error\n";
  for (const ConfigurationSummary& s : sorted)
    if (s.onFront || !frontOnly)
      csv += fmt::format("{},{},{},{},{},{},{},{}\n", s.label, number(s.ms), number(s.rmse),
                         s.onFront ? 1 : 0, s.workload, number(s.rmseCovered), number(s.p99),
                         number(s.error()));
  return csv;
}

std::string curvesCsv(const std::vector<ConfigurationSummary>& summaries) {
  const char* names[] = {"paper", "adaptive", "other"};
  std::vector<std::string> order;
  for (const auto& s : summaries)
    if (std::find(order.begin(), order.end(), s.workload) == order.end())
      order.push_back(s.workload);
  std::vector<ConfigurationSummary> sorted = summaries;
  const auto rank = [&](const std::string& w) {
    return std::find(order.begin(), order.end(), w) - order.begin();
  };
  std::stable_sort(sorted.begin(), sorted.end(), [&](const auto& a, const auto& b) {
    if (rank(a.workload) != rank(b.workload)) return rank(a.workload) < rank(b.workload);
    const Family fa = familyOf(a.config), fb = familyOf(b.config);
    if (fa != fb) return fa < fb;
    return fa != Family::Other && a.config.setting < b.config.setting;
  });
  std::string csv =
      "workload,family,configuration,gpu_ms_median,gpu_ms_worst,error,error_name,rmse_covered_"
      "median,rmse_covered_worst,p99_err_median,rmse_median,on_front\n";
  for (const ConfigurationSummary& s : sorted)
    csv +=
        fmt::format("{},{},{},{},{},{},{},{},{},{},{},{}\n", s.workload,
                    names[int(familyOf(s.config))], s.label, number(s.ms), number(s.msWorst),
                    number(s.error()), s.errorName(), number(s.rmseCovered),
                    number(s.rmseCoveredWorst), number(s.p99), number(s.rmse), s.onFront ? 1 : 0);
  return csv;
}

std::string summaryMarkdown(const Results& r, const std::vector<ConfigurationSummary>& summaries) {
  const int w = r.rows.empty() ? 0 : r.rows.front().widthPx;
  const int h = r.rows.empty() ? 0 : r.rows.front().heightPx;
  std::string md = fmt::format(
      "# Benchmark summary\n\nRenderer: {} ({}). Image {}x{}, {} frames per measurement after "
      "2 warm-up frames. Time is the GPU time of all passes from timer queries. Error is "
      "against the CPU double-precision reference at the same size, in 8-bit units: "
      "`rmse_covered`, `p99` (99th percentile of the per-pixel largest channel error) over the "
      "pixels where the volume shows in the reference (where it differs from the same view "
      "without the volume), and `max err` and `RMSE picture` over the whole picture. A view "
      "that covers fewer than {} pixels has no covered errors (—).\n\n",
      r.renderer, r.version, w, h, r.frames, reference::kMinCoveredPixels);
  md +=
      "| workload | suite | field | transfer function | views | grid "
      "|\n|---|---|---|---|---|---|\n";
  for (const WorkloadInfo& i : r.workloads)
    md += fmt::format("| {} | {} | {} | {} | {} | {}x{}x{} |\n", i.name, i.suite, i.field,
                      i.transfer, i.views, i.nx, i.ny, i.nz);
  for (const WorkloadInfo& i : r.workloads) {
    std::vector<ConfigurationSummary> mine;
    for (const auto& s : summaries)
      if (s.workload == i.name) mine.push_back(s);
    md += fmt::format("\n## Workload {} ({} views)\n\n", i.name, i.views);
    md += headline(mine);
    const std::string perView = perViewTable(r, i.name);
    if (!perView.empty()) md += "\n### adaptive/0.5 against paper/128 at every view\n\n" + perView;
    md += "\n### Every configuration (over the views)\n\n" + configurationTable(summaries, i.name);
    const std::string standing = standingTable(mine);
    if (!standing.empty())
      md +=
          "\n### On paper's curve (medians, interpolated between paper's settings in log "
          "time and log error)\n\n" +
          standing;
    md += "\n### Where the time goes: each pass, median over the views (GPU ms)\n\n" +
          passesTable(r, i.name);
  }
  if (!r.convergence.empty()) {
    md +=
        "\n## The reference's own error\n\nThe reference at its workload's step (what every "
        "error above is measured against: 1/8 voxel, 1/32 in the stability suite) against a "
        "quarter of that step, at each workload's middle view: the errors above are meaningful "
        "only above these.\n\n| workload | view | k | covered | "
        "RMSE covered | p99 | max |\n|---|---|---|---|---|---|---|\n";
    for (const Convergence& c : r.convergence)
      md += fmt::format("| {} | {} | {} | {:.1f} % | {} | {} | {:.0f} |\n", c.workload, c.view,
                        c.exaggeration, 100.0 * c.error.coveredFraction,
                        c.error.enoughCoverage() ? cell(c.error.rmseCovered, 3) : "—",
                        c.error.enoughCoverage() ? cell(c.error.p99Covered, 0) : "—",
                        c.error.maxError);
  }
  if (!r.baselines.empty())
    md +=
        "\n## The Cartesian-resampling baseline\n\nThe spherical grid resampled into a box "
        "(east, north, up at the extent's centre) with voxels the size of the data's cells "
        "there (scale 1; grown where the box would exceed 2^26 voxels), ray-cast with "
        "half-voxel steps. It is resampled again for every k.\n\n" +
        baselineTable(r);
  for (const WorkloadInfo& i : r.workloads)
    if (i.suite == "fig13")
      md += fmt::format(
          "\nThe spherical volume texture itself ({}): {}x{}x{}, {:.0f} MB as RG32F, for every "
          "k.\n",
          i.name, i.nx, i.ny, i.nz, double(i.nx * i.ny * i.nz) * 8.0 / 1.0e6);
  return md;
}

std::string fpsCsv(const Results& r) {
  // The fig13 workload's distances and exaggerations, in run order.
  std::vector<double> distances, ks;
  std::string workload;
  for (const Measurement& m : r.rows) {
    if (m.suite != "fig13" || (!workload.empty() && m.workload != workload)) continue;
    workload = m.workload;
    if (std::find(distances.begin(), distances.end(), m.distanceKm) == distances.end())
      distances.push_back(m.distanceKm);
    if (std::find(ks.begin(), ks.end(), m.exaggeration) == ks.end()) ks.push_back(m.exaggeration);
  }
  std::sort(distances.begin(), distances.end(), std::greater<>());
  const auto at = [&](const char* label, double d, double k) -> const Measurement* {
    for (const Measurement& m : r.rows)
      if (m.workload == workload && m.distanceKm == d && m.exaggeration == k &&
          m.config.label() == label)
        return &m;
    return nullptr;
  };
  std::vector<std::string> columns;
  for (double k : ks)
    for (const char* label : {kDefault, kPaper})
      columns.push_back(fmt::format("{} k={}", label, k));
  std::string csv = "distance_km," + fmt::format("{}", fmt::join(columns, ",")) + "\n";
  for (double d : distances) {
    csv += number(d);
    for (double k : ks)
      for (const char* label : {kDefault, kPaper}) {
        const Measurement* m = at(label, d, k);
        csv += m ? "," + number(1000.0 / std::max(m->msMedian, 1e-9)) : ",";
      }
    csv += "\n";
  }
  return csv;
}

std::string gnuplotScript(const std::filesystem::path& folder, const Results& r) {
  const std::string dir = folder.string();
  std::string gp =
      "set datafile separator ','\nset datafile columnheaders\nset terminal pngcairo size "
      "900,600\nset key outside noautotitle\nset termoption noenhanced\n";
  std::vector<double> ks;
  for (const Measurement& m : r.rows)
    if (m.suite == "fig13" && std::find(ks.begin(), ks.end(), m.exaggeration) == ks.end())
      ks.push_back(m.exaggeration);
  if (!ks.empty()) {
    gp += fmt::format(
        "set output '{0}/fps_vs_distance.png'\nset xlabel 'distance (km)'\n"
        "set ylabel 'frames per second (GPU time)'\n"
        "set title 'fig13: adaptive/0.5 (solid) and paper/128 (dashed), one curve per "
        "exaggeration'\nplot ",
        dir);
    for (std::size_t i = 0; i < ks.size(); ++i)
      gp += fmt::format(
          "{0}'{1}/fps.csv' using 'distance_km':'adaptive/0.5 k={2}' with linespoints lw 2 lt "
          "{3} pt 7 ps 0.6 title 'k={2} adaptive', '{1}/fps.csv' using 'distance_km':'paper/128 "
          "k={2}' with linespoints lw 2 lt {3} dt 2 pt 6 ps 0.6 title 'k={2} paper'",
          i ? ", " : "", dir, ks[i], i + 1);
    gp += "\n";
  }
  gp += fmt::format(
      "set output '{0}/error_vs_time.png'\nset xlabel 'GPU ms per frame'\n"
      "set ylabel 'RMSE over the covered pixels (8-bit units)'\nset logscale xy\n"
      "set title 'error against time, every view of every workload'\n"
      "plot '{0}/results.csv' using (strcol('method') eq 'paper' && column('covered_enough') == "
      "1 ? column('gpu_ms_median') : NaN):'rmse_covered' with points title 'paper', "
      "'{0}/results.csv' using (strcol('method') eq 'adaptive' && column('covered_enough') == 1 "
      "? column('gpu_ms_median') : NaN):'rmse_covered' with points title 'adaptive'\n",
      dir);
  // One curve plot per workload: paper's and adaptive's settings as lines, the front, labels.
  for (const WorkloadInfo& w : r.workloads)
    gp += fmt::format(
        "set output '{0}/curve_{1}.png'\nset title 'workload {1}: median GPU time against "
        "median error over {2} views'\nset key inside top right\nset ylabel 'error (8-bit "
        "units; curves.csv error_name)'\n"
        "plot '{0}/curves.csv' using (strcol('workload') eq '{1}' && strcol('family') eq "
        "'paper' ? column('gpu_ms_median') : NaN):'error' with linespoints lw 2 pt 6 title "
        "'paper (32 … 1024 samples)', '{0}/curves.csv' using (strcol('workload') eq '{1}' && "
        "strcol('family') eq 'adaptive' ? column('gpu_ms_median') : NaN):'error' with "
        "linespoints lw 2 pt 7 title 'adaptive (steps)', '{0}/curves.csv' using "
        "(strcol('workload') eq '{1}' && column('on_front') == 1 ? column('gpu_ms_median') : "
        "NaN):'error' with points pt 4 ps 2 title 'Pareto front', '{0}/curves.csv' using "
        "(strcol('workload') eq '{1}' && strcol('family') eq 'other' ? column('gpu_ms_median') : "
        "NaN):'error' with points pt 2 title 'other configurations', '{0}/curves.csv' using "
        "(strcol('workload') eq '{1}' ? column('gpu_ms_median') : NaN):'error':'configuration' "
        "with labels offset 0,1 font ',8'\n",
        dir, w.name, w.views);
  return gp;
}

}  // namespace atmo::bench
