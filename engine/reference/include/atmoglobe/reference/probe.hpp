#pragma once
/** @file
 * Values at points, sampled exactly as the renderers sample them (`atmoglobe probe`, the
 * section's samples, the tests' checks of what a pixel shows).
 */
#include <memory>

namespace atmo::reference {

struct ReferenceScene;

/** @brief What a probe found at a point. */
struct ProbeValue {
  enum class Status { Value, Missing, Outside };
  Status status = Status::Outside;
  double value = 0.0;  ///< data units, where status is Value
};

/**
 * @brief Values at geographic points exactly as the renderers sample them: the same axes and
 * lookups, trilinear in index space, the same missing rule (interpolated validity below ½ is
 * missing), the same time blend, the values the scene's format stores. Heights are metres
 * above sea level, not exaggerated. Outside the data's extent or altitude range: Outside.
 */
class Probe {
 public:
  explicit Probe(const ReferenceScene& scene);
  ~Probe();
  Probe(const Probe&) = delete;
  Probe& operator=(const Probe&) = delete;
  ProbeValue at(double longitudeRadians, double latitudeRadians, double heightMeters) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace atmo::reference
