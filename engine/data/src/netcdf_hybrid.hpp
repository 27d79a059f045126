#pragma once
// Private to engine/data: CF hybrid sigma-pressure levels (atmosphere_hybrid_sigma_pressure_
// coordinate), p(k) = a(k)·p0 + b(k)·ps or ap(k) + b(k)·ps, whose heights differ per column. The
// reader keeps each column's own levels (their heights, heights()), its axis each level's
// altitude at the first step's mean surface pressure; with --resample it resamples each column
// onto that axis.
#include <map>
#include <string>
#include <vector>

#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "netcdf_common.hpp"

namespace atmo::data {

class HybridLevels {
 public:
  /** Reads the formula terms of axis @p vert of file @p source (errors name both). */
  static Result<HybridLevels> open(const std::string& source, const AxisInfo& vert,
                                   const std::map<int, AxisInfo>& all);
  /** The fixed axis: each level's altitude at the reference pressure, in the file's order. */
  std::vector<double> fixedAltitudes() const;
  /** The first step's mean surface pressure, Pa. */
  double referencePressure() const { return reference_; }
  /** The surface pressure of a step in the file's own lon/lat order (lon fastest), Pa. */
  Result<std::vector<double>> surfacePressure(std::size_t step) const;
  /**
   * Each column of @p f (served order, @p ps likewise) from its own levels onto the ascending
   * @p fixed altitudes, or back from them; @p flipZ: the file's levels run downward. An error
   * where a column's levels do not rise (a pressure that is not positive, or levels out of
   * order: the file's coefficients or surface pressure are wrong), naming @p step.
   */
  Status resample(Field& f, const std::vector<double>& ps, const std::vector<double>& fixed,
                  bool flipZ, bool back, std::size_t step) const;
  /**
   * Each node's height (metres above sea level, US standard atmosphere of its pressure) of
   * an @p nx × @p ny × @p nz field in the served order (ascending levels: @p flipZ as for
   * resample), for its columns' own levels (Dataset::columnLevels()); the same error as
   * resample where a column's levels do not rise.
   */
  Result<std::vector<float>> heights(const std::vector<double>& ps, std::size_t nx,
                                     std::size_t ny, std::size_t nz, bool flipZ,
                                     std::size_t step) const;

 private:
  Status findSurfacePressure(const std::string& name, const AxisInfo& vert,
                             const std::map<int, AxisInfo>& all);
  std::string source_;
  std::vector<double> a_, b_;  // file level order; a already multiplied by p0
  int psGroup_ = -1, psVar_ = -1;
  std::vector<Role> psRoles_;           // per dimension of ps, in the file's order
  std::vector<std::size_t> psLengths_;  // their lengths
  double psScale_ = 1.0, psOffset_ = 0.0;
  double reference_ = 101325.0;
};

}  // namespace atmo::data
