#pragma once
// Private to engine/data: CF's column-dependent vertical coordinates (CF appendix D), whose
// heights differ per column:
//   atmosphere_hybrid_sigma_pressure_coordinate  p = a·p0 + b·ps (or ap + b·ps), each node at
//                                                the US standard atmosphere's height of p;
//   atmosphere_hybrid_height_coordinate          z = a + b·orog;
//   atmosphere_sleve_coordinate                  z = a·ztop + b1·zsurf1 + b2·zsurf2.
// The reader keeps each column's own levels (their heights, heights()), its axis each level's
// height over the first step's mean surface fields; with --resample it resamples each column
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
  enum class Form { SigmaPressure, Height, Sleve };
  /** A step's surface fields (ps; orog; zsurf1 and zsurf2), each lon fastest. */
  using Surfaces = std::vector<std::vector<double>>;

  /** True for the standard names open() reads. */
  static bool isHybrid(const std::string& standardName);
  /** Reads the formula terms of axis @p vert of file @p source (errors name both). */
  static Result<HybridLevels> open(const std::string& source, const AxisInfo& vert,
                                   const std::map<int, AxisInfo>& all);
  Form form() const { return form_; }
  /** The fixed axis: each level's altitude over the first step's mean surface fields, in the
   * file's order. */
  std::vector<double> fixedAltitudes() const;
  /** What the fixed axis is taken over, for messages ("the mean surface pressure 985.3 hPa"). */
  std::string reference() const;
  /** "hybrid sigma-pressure", "hybrid height" or "SLEVE". */
  const char* name() const;
  /** A step's surface fields in the file's own lon/lat order (lon fastest), SI units. */
  Result<Surfaces> surfaces(std::size_t step) const;
  /**
   * Each column of @p f (served order, @p s likewise) from its own levels onto the ascending
   * @p fixed altitudes, or back from them; @p flipZ: the file's levels run downward. An error
   * where a column's levels do not rise (a pressure that is not positive, or levels out of
   * order: the file's coefficients or surface fields are wrong), naming @p step.
   */
  Status resample(Field& f, const Surfaces& s, const std::vector<double>& fixed, bool flipZ,
                  bool back, std::size_t step) const;
  /**
   * Each node's height (metres above sea level) of an @p nx × @p ny × @p nz field in the
   * served order (ascending levels: @p flipZ as for resample), for its columns' own levels
   * (Dataset::columnLevels()); the same error as resample where a column's levels do not rise.
   */
  Result<std::vector<float>> heights(const Surfaces& s, std::size_t nx, std::size_t ny,
                                     std::size_t nz, bool flipZ, std::size_t step) const;

 private:
  // A surface field of the formula (ps, orog, zsurf1, zsurf2): on (time,) lat, lon.
  struct Surface {
    std::string name;
    int group = -1, var = -1;
    std::vector<Role> roles;           // per dimension, in the file's order
    std::vector<std::size_t> lengths;  // their lengths
    double scale = 1.0, offset = 0.0;  // packing, then units to SI
  };
  Status findSurface(const std::string& name, const AxisInfo& vert,
                     const std::map<int, AxisInfo>& all, Surface& out) const;
  Result<std::vector<double>> read(const Surface& s, std::size_t step) const;
  // Level @p k's (file order) height over column @p c of @p s; @p pressure gets the
  // sigma-pressure form's pressure (NaN for the height forms).
  double height(std::size_t k, const Surfaces& s, std::size_t c, double& pressure) const;
  // The error for a column that does not rise at served (i, j), level @p kn (file order).
  Error fold(std::size_t i, std::size_t j, std::size_t step, std::size_t kn, double h,
             double below, double pressure) const;
  static Status readSleve(HybridLevels& h, std::map<std::string, std::string>& terms,
                          const AxisInfo& vert, const std::map<int, AxisInfo>& all);
  static Status readSigmaPressure(HybridLevels& h, std::map<std::string, std::string>& terms,
                                  const AxisInfo& vert, const std::map<int, AxisInfo>& all);

  std::string source_;
  Form form_ = Form::SigmaPressure;
  std::vector<double> a_, b_, b2_;  // file level order; a already multiplied by p0 (or ztop)
  std::vector<Surface> surfaces_;
  std::vector<double> mean_;  // each surface field's mean over step 0
};

}  // namespace atmo::data
