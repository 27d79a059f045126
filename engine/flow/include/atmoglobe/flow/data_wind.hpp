#pragma once
/** @file
 * A dataset's own wind as a WindField, and its other variables along the lines: every value
 * sampled as the renderers and `atmoglobe probe` sample (reference::Probe: the grid's own
 * coordinates, trilinear in index space, the same missing rule), blended linearly between the
 * two steps around a time as the renderers blend a fractional time. Only the steps around the
 * time being integrated are held (two a variable).
 */
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/trajectory_file.hpp"
#include "atmoglobe/flow/trace.hpp"
#include "atmoglobe/flow/wind.hpp"
#include "atmoglobe/geo/earth.hpp"
#include "atmoglobe/reference/probe.hpp"

namespace atmo::flow {

/** @brief The variables the wind is read from: east (or the grid's x), north (or y) and,
 * where the data has it, up (m/s). */
struct WindVariables {
  std::string u, v, w;  ///< w empty: no vertical wind (lines keep their height)
  /** @brief u and v follow the grid's axes, not east and north (WRF's U/V and ua/va on a
   * Lambert or polar stereographic lattice, CF's grid_eastward_wind and x_wind, a rotated
   * pole's winds); they are turned to the ground's east and north at each point. */
  bool gridRelative = false;
  /** @brief Found, not named: an upward wind the data has but does not serve on the
   * horizontal wind's grid, left out (the lines keep their height), in words; else empty. */
  std::string leftOut;
};

/**
 * @brief The wind of @p dataset: @p given ("U,V" or "U,V,W", the user's `--wind`) checked
 * against its variables, or where empty found by CF standard name (eastward_wind,
 * northward_wind, upward_air_velocity; grid_eastward_wind, x_wind and their pairs), then by
 * name (U/V/W, ua/va/wa, u/v/w). Errors name what is missing and list what there is. A variable
 * in m s-1 is expected (its units checked where the file gives them).
 */
Result<WindVariables> findWind(const data::Dataset& dataset, const std::string& given,
                               const std::string& option = "--wind");

/** @brief Every seed (geographic, true heights) inside @p dataset's data at time @p t of
 * @p wind, else a usage error naming the first that is not (counted from 1), its place and
 * the data's heights. */
Status checkSeeds(WindField& wind, const std::vector<geo::Cartographic>& seeds, double t,
                  const data::Dataset& dataset);

/** @brief The seconds of @p dataset's time axis at the (fractional) step @p step. */
double timeOfStep(const data::Dataset& dataset, double step);

/** @brief Variables of one dataset sampled at points and times, holding the (at most two) steps
 * around the times prepared. */
class StepSamples {
 public:
  StepSamples(std::shared_ptr<const data::Dataset> dataset, std::vector<std::string> variables);
  ~StepSamples();
  /** @brief Loads the steps around [t0, t1] (seconds of the time axis; within one step's span
   * or at one time) and lets go of the others; an error names the variable and step. */
  Status prepare(double t0, double t1);
  /** @brief Variable @p index (the constructor's order) at @p point and time @p t (prepared):
   * missing where either step's value is. */
  reference::ProbeValue at(std::size_t index, const geo::Cartographic& point, double t) const;
  const std::vector<std::string>& variables() const { return variables_; }
  const data::Dataset& dataset() const { return *dataset_; }

 private:
  struct Step;
  std::shared_ptr<const data::Dataset> dataset_;
  std::vector<std::string> variables_;
  std::map<std::size_t, std::unique_ptr<Step>> steps_;
};

/** @brief @p dataset's wind (findWind's), as a WindField in the data's time (seconds of its
 * time axis). */
class DataWind final : public WindField {
 public:
  DataWind(std::shared_ptr<const data::Dataset> dataset, WindVariables wind);
  WindSample at(const glm::dvec3& positionMeters, double timeSeconds) const override;
  Status prepare(double t0, double t1) override { return samples_.prepare(t0, t1); }
  std::vector<double> breaks(double t0, double t1) const override;
  double lastTime() const override;
  double firstTime() const override;

 private:
  glm::dvec3 toEarth(const geo::Cartographic& at, double u, double v) const;
  WindVariables wind_;
  StepSamples samples_;
};

/** @brief A trace's lines and what was sampled along them, as a table (one row a point). */
struct SampledLines {
  std::vector<TraceLine> lines;
  std::vector<std::string> variables;  ///< sampled at every point, their units beside
  std::vector<std::string> units;
  /** @brief [variable][point], the points of every line in order; NaN: missing or outside. */
  std::vector<std::vector<double>> values;
};

/**
 * @brief Samples @p variables of @p dataset at every point of @p lines: at the data time
 * @p startSeconds + the point's time (pathlines), or at @p startSeconds itself where
 * @p frozen (streamlines). The steps are read in time order, two at a time.
 */
Result<SampledLines> sampleAlong(std::shared_ptr<const data::Dataset> dataset,
                                 std::vector<TraceLine> lines,
                                 const std::vector<std::string>& variables, double startSeconds,
                                 bool frozen);

/** @brief @p sampled as a file's table: each line's points (longitude, latitude in degrees,
 * heights above sea level), its end, and the variables sampled; the caller names the source,
 * release time, kind and method. */
data::TrajectoryTable tableOf(const SampledLines& sampled);

}  // namespace atmo::flow
