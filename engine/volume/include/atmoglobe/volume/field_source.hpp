#pragma once
/** @file
 * A 2D field on the globe, the engine side every front end uses: loadField reads the step(s)
 * of request.hpp's FieldRequest at a data time and makes the colours by the volume's rules
 * (transfer_defaults.hpp: the preset by what the variable is, the range from the step's
 * values). The GPU side is globe::FieldLayer; the
 * sampling rule data/surface_grid.hpp. No GL here.
 */
#include <memory>
#include <string>
#include <vector>

#include "atmoglobe/core/parse.hpp"
#include "atmoglobe/core/result.hpp"
#include "atmoglobe/data/dataset.hpp"
#include "atmoglobe/data/surface_grid.hpp"
#include "atmoglobe/volume/request.hpp"
#include "atmoglobe/volume/transfer_function.hpp"

namespace atmo::volume {

/** @brief A field loaded at a data time: its grid, the two steps about the time, its colours. */
struct LoadedField {
  /** @brief The file's 2D fields (data::openSurfaceNetcdf): one level, the file's steps. */
  std::shared_ptr<const data::Dataset> dataset;
  std::string variable, units, longName;
  data::SurfaceGrid grid;
  TransferFunction transfer;
  double opacity = 1.0;
  /** @brief The 0-based (fractional) step drawn. */
  double time = 0.0;
  /** @brief The steps about it (floor(time) and the one after, the same at the last) and the
   * blend between them. */
  std::size_t stepIndex = 0, nextIndex = 0;
  std::shared_ptr<const std::vector<float>> step, next;
  double blend = 0.0;
};

/**
 * @brief Reads @p request's variable of @p surface (a dataset of 2D fields) at @p time and makes
 * its colours. Errors name --field (an unknown variable, with the valid ones), --time (outside
 * the file's steps) or the file.
 */
Result<LoadedField> loadField(std::shared_ptr<const data::Dataset> surface,
                              const FieldRequest& request, double time);

/** @brief The range loadField gives @p field's colours where none is asked for, from the step
 * it holds (the viewer's Auto): no read. */
Result<ValueRange> defaultFieldRange(const LoadedField& field);

/** @brief @p field at another data time: the steps that change are read (its colours and range
 * are kept). True when its steps changed (a GPU layer uploads them again). */
Result<bool> moveField(LoadedField& field, double time);

}  // namespace atmo::volume
