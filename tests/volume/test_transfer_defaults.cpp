// The colours and range a variable gets when none are asked for (transfer_defaults.hpp).
#include <catch2/catch.hpp>

#include <cmath>
#include <numeric>

#include "atmoglobe/volume/transfer_defaults.hpp"

using namespace atmo;
using namespace atmo::volume;

namespace {

data::Variable variableOf(std::string name, std::string units, std::string standard = "",
                          std::string longName = "") {
  data::Variable v;
  v.name = std::move(name);
  v.units = std::move(units);
  v.standardName = std::move(standard);
  v.longName = std::move(longName);
  return v;
}

}  // namespace

TEST_CASE("default presets follow what the variable is: name, CF standard name, units") {
  // WRF's and Isabel's names.
  CHECK(defaultTransferName(variableOf("QCLOUD", "kg kg-1")) == "cloud");
  CHECK(defaultTransferName(variableOf("QRAIN", "kg/kg")) == "cloud");
  CHECK(defaultTransferName(variableOf("W", "m s-1")) == "diverging");
  CHECK(defaultTransferName(variableOf("TC", "degC")) == "thermal");
  // CF standard names, whatever the variable is called.
  CHECK(defaultTransferName(variableOf("var1", "1", "specific_humidity")) == "cloud");
  CHECK(defaultTransferName(variableOf("var2", "m s-1", "eastward_wind")) == "diverging");
  CHECK(defaultTransferName(variableOf("var3", "", "sea_water_temperature")) == "thermal");
  CHECK(defaultTransferName(variableOf("zeta", "s-1", "atmosphere_relative_vorticity")) == "diverging");
  // Units alone: a mixing ratio, a temperature in kelvin.
  CHECK(defaultTransferName(variableOf("x", "kg kg-1")) == "cloud");
  CHECK(defaultTransferName(variableOf("air", "K")) == "thermal");
  // A speed is a magnitude, not signed; a height is sequential.
  CHECK(defaultTransferName(variableOf("SPEED", "m/s", "", "wind speed")) == "viridis");
  CHECK(defaultTransferName(variableOf("z", "m", "geopotential_height")) == "viridis");
}

TEST_CASE("the default range is the 1st to 99th percentile of the values") {
  std::vector<float> v(1001);
  std::iota(v.begin(), v.end(), 0.0f);  // 0 .. 1000
  v[0] = -1.0e6f;                       // an outlier at each end does not set the range
  v[1000] = 1.0e6f;
  const ValueRange r = defaultRange(v);
  // Nearest rank: 1 % of 1000 intervals is value 10, 99 % is 990 (exact for this ramp).
  CHECK(r.min == Approx(10.0));
  CHECK(r.max == Approx(990.0));
}

TEST_CASE("a mostly-zero field's default range is that of where it is present") {
  // 95 % zeros (clear air) and a cloud whose values run 1 .. 100: the plain 99th percentile
  // would fall inside the cloud's lowest values (about 80 of them); the rule takes the cloud's.
  std::vector<float> v(1900, 0.0f);
  for (int i = 1; i <= 100; ++i) v.push_back(float(i));
  const ValueRange r = defaultRange(v);
  CHECK(r.min == 0.0);
  CHECK(r.max == Approx(99.0));  // nearest rank 99 % of the 100 cloud values
  // Clear air that is not quite 0 (a smooth model field's 1e-10): absent all the same.
  for (float& x : v)
    if (x == 0.0f) x = 1.0e-10f;
  const ValueRange nearly = defaultRange(v);
  CHECK(nearly.min == Approx(1.0e-10));
  CHECK(nearly.max == Approx(99.0));
  // Only one value: an empty range, which makeTransfer widens.
  const ValueRange flat = defaultRange(std::vector<float>(10, 3.0f));
  CHECK(flat.min == 3.0);
  CHECK(flat.max == 3.0);
  CHECK(std::isnan(defaultRange(std::vector<float>{}).min));
}

TEST_CASE("a volume's default range leaves missing voxels out") {
  // Only the top of 8 levels is valid, 1 .. 64. The missing voxels far from it hold the valid
  // minimum (prepared_volume.hpp): counted, 5 levels of 1s would make the field "mostly
  // absent" and the range start at 1; left out, the range is the 64 values' 1st percentile, 2.
  data::Field f{8, 8, 8, std::vector<float>(512, NAN)};
  for (std::size_t i = 0; i < 64; ++i) f.values[448 + i] = float(i + 1);
  const auto p = PreparedVolume::prepare(f, "t").value();
  const ValueRange r = defaultRange(p);
  CHECK(r.min == Approx(2.0));
  CHECK(r.max == Approx(63.0));
}

TEST_CASE("a slice's values are those at its height, interpolated between levels") {
  // Values equal to the level index: a slice a quarter of the way from level 1 to 2 reads 1.25.
  data::Field f{4, 3, 5, std::vector<float>(60)};
  for (std::size_t i = 0; i < f.values.size(); ++i) f.values[i] = float(i / 12);
  const auto p = PreparedVolume::prepare(f, "t").value();
  VolumePlacement placement;
  placement.nx = 4, placement.ny = 3, placement.nz = 5;
  placement.bottomMeters = 0.0;
  placement.topMeters = 4000.0;  // levels 1000 m apart
  const auto values = sliceValues(p, placement, 1250.0, nullptr);
  REQUIRE(values.size() == 12);
  for (float x : values) CHECK(x == Approx(1.25f));
  // Above a ground 1000 m high everywhere, 250 m up is the same height.
  const std::vector<float> ground(12, 1000.0f);
  for (float x : sliceValues(p, placement, 250.0, &ground)) CHECK(x == Approx(1.25f));
}

TEST_CASE("makeTransfer: the default preset and range, a diverging range symmetric about 0") {
  const auto cloud = makeTransfer({}, variableOf("QCLOUD", "kg kg-1"), {0.0, 2.0e-3}).value();
  CHECK(cloud.colormapName() == "cloud");
  CHECK(cloud.minValue() == 0.0);
  CHECK(cloud.maxValue() == Approx(2.0e-3));
  const auto w = makeTransfer({}, variableOf("W", "m s-1"), {-2.0, 5.0}).value();
  CHECK(w.minValue() == -5.0);
  CHECK(w.maxValue() == 5.0);
  // Nothing valid shown, or one value: still a usable, non-empty range.
  const auto none = makeTransfer({}, variableOf("T", "K"), {NAN, NAN}).value();
  CHECK(none.maxValue() > none.minValue());
  TransferRequest asked;
  asked.range = ValueRange{1.0, 3.0};
  const auto given = makeTransfer(asked, variableOf("QCLOUD", "kg kg-1"), {0.0, 2.0e-3}).value();
  CHECK(given.minValue() == 1.0);
  CHECK(given.maxValue() == 3.0);
}
