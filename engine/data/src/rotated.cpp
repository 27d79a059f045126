#include "atmoglobe/data/rotated.hpp"

#include <fmt/format.h>

namespace atmo::data {

namespace {

class RotatedPlacement final : public Dataset {
 public:
  RotatedPlacement(std::shared_ptr<const Dataset> d, const geo::GridRotation& rotation)
      : d_(std::move(d)) {
    describeAs(*d_);
    const geo::GeoExtent& e = d_->extent();
    const double lon0 = e.centerLongitudeRadians(), lat0 = e.centerLatitudeRadians();
    for (double& v : lon_.values) v = geo::wrapLongitude(v - lon0);
    for (double& v : lat_.values) v -= lat0;
    lon_.classify();
    lat_.classify();
    extent_ = geo::GeoExtent::fromDegrees(geo::degrees(lon_.values.front()),
                                          geo::degrees(lat_.values.front()),
                                          geo::degrees(lon_.values.back()),
                                          geo::degrees(lat_.values.back()))
                  .value();
    gridRotation_ = rotation;
  }
  Result<Field> readStep(const std::string& v, std::size_t step) const override {
    return d_->readStep(v, step);
  }
  Result<Field> readLevels(const std::string& v, std::size_t step, std::size_t first,
                           std::size_t count) const override {
    return d_->readLevels(v, step, first, count);
  }
  Result<Field> readWindow(const std::string& v, std::size_t step, const ColumnWindow& w,
                           std::size_t first, std::size_t count) const override {
    return d_->readWindow(v, step, w, first, count);
  }
  std::size_t levelsPerChunk(const std::string& v) const override { return d_->levelsPerChunk(v); }

 private:
  std::shared_ptr<const Dataset> d_;
};

}  // namespace

Result<std::unique_ptr<Dataset>> aboutRotatedPole(std::shared_ptr<const Dataset> dataset,
                                                  const geo::GridRotation& rotation) {
  if (dataset->extent().isGlobal() || dataset->longitude().wraps)
    return makeError(fmt::format("{}: a global grid cannot be placed about a rotated pole; "
                                 "expected a regional one",
                                 dataset->source()));
  if (!dataset->gridRotation().isIdentity())
    return makeError(fmt::format("{}: already about a rotated pole ({})", dataset->source(),
                                 dataset->gridRotation().describe()));
  return std::unique_ptr<Dataset>(std::make_unique<RotatedPlacement>(std::move(dataset), rotation));
}

}  // namespace atmo::data
