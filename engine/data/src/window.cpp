#include "atmoglobe/data/window.hpp"

#include <fmt/format.h>

#include <cassert>
#include <numbers>

namespace atmo::data {

namespace {

class WindowDataset final : public Dataset {
 public:
  WindowDataset(std::shared_ptr<const Dataset> whole, const ColumnWindow& w)
      : whole_(std::move(whole)), window_(w) {
    const Dataset& d = *whole_;
    describeAs(d);
    const Axis& lon = d.longitude();
    lon_.values.clear();
    for (std::size_t i = 0; i < w.nx; ++i) {
      const std::size_t at = w.x0 + i;
      // Past the seam, a turn on: the window's longitudes ascend.
      lon_.values.push_back(at < lon.size() ? lon.values[at]
                                            : lon.values[at - lon.size()] + 2.0 * std::numbers::pi);
    }
    lon_.classify();
    lon_.wraps = false;
    lat_.values.assign(d.latitude().values.begin() + std::ptrdiff_t(w.y0),
                       d.latitude().values.begin() + std::ptrdiff_t(w.y0 + w.ny));
    lat_.classify();
    if (!d.groundHeight().empty()) {
      Field ground{lon.size(), d.latitude().size(), 1, d.groundHeight()};
      Field part{w.nx, w.ny, 1, std::vector<float>(w.columns())};
      copyWindow(ground, w, part, 0);
      groundMeters_ = std::move(part.values);
    }
  }

  // The extent of the window's outer points (the data is defined between its samples).
  Status placeExtent() {
    if (auto lattice = this->lattice()) {
      extent_ = lattice->geographicBounds();
      return Ok{};
    }
    constexpr double kDeg = 180.0 / std::numbers::pi;
    auto e = geo::GeoExtent::fromDegrees(lon_.values.front() * kDeg, lat_.values.front() * kDeg,
                                         lon_.values.back() * kDeg, lat_.values.back() * kDeg);
    if (!e) return e.error();
    extent_ = e.value();
    return Ok{};
  }

  Result<Field> readStep(const std::string& name, std::size_t step) const override {
    return whole_->readWindow(name, step, window_, 0, vertical_.size());
  }
  Result<Field> readLevels(const std::string& name, std::size_t step, std::size_t first,
                           std::size_t count) const override {
    return whole_->readWindow(name, step, window_, first, count);
  }
  // A window of the window is one of the whole.
  Result<Field> readWindow(const std::string& name, std::size_t step, const ColumnWindow& w,
                           std::size_t first, std::size_t count) const override {
    if (auto s = checkWindow(w); !s) return s.error();
    ColumnWindow inner = w;
    inner.x0 = (window_.x0 + w.x0) % std::max<std::size_t>(whole_->longitude().size(), 1);
    inner.y0 = window_.y0 + w.y0;
    return whole_->readWindow(name, step, inner, first, count);
  }

 private:
  std::shared_ptr<const Dataset> whole_;
  ColumnWindow window_;
};

}  // namespace

Result<std::shared_ptr<const Dataset>> windowDataset(std::shared_ptr<const Dataset> whole,
                                                     const ColumnWindow& window) {
  assert(whole);
  const std::size_t nx = whole->longitude().size(), ny = whole->latitude().size();
  const bool wraps = whole->longitude().wraps;
  if (window.nx < 2 || window.ny < 2 || window.y0 + window.ny > ny || window.nx > nx ||
      (!wraps && window.x0 + window.nx > nx) || window.x0 >= nx)
    return makeError(
        fmt::format("{}: window of columns {}+{} x {}+{}: expected at least two "
                    "points each way within the grid's {}x{}",
                    whole->source(), window.x0, window.nx, window.y0, window.ny, nx, ny));
  if (window.ny == ny && (window.nx == nx && (window.x0 == 0 || wraps))) return whole;
  auto d = std::make_shared<WindowDataset>(std::move(whole), window);
  if (auto s = d->placeExtent(); !s)
    return makeError(fmt::format("{}: window {}+{} x {}+{}: {}", d->source(), window.x0, window.nx,
                                 window.y0, window.ny, s.error().message));
  return std::shared_ptr<const Dataset>(std::move(d));
}

}  // namespace atmo::data
