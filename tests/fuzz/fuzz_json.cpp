// The JSON formats a user hands the program, on arbitrary text: the first byte picks the
// reader (a transfer function, a camera path, a GeoJSON overlay), the rest is the document.
// Each answers with a value or one error; an exception escaping, a crash or a sanitizer report
// is a failure. (View state files are read by app/cli/view_state.cpp, outside these libraries:
// not yet fuzzed.)
#include <cstdint>
#include <string>

#include "atmoglobe/film/camera_path.hpp"
#include "atmoglobe/globe/vectors.hpp"
#include "atmoglobe/volume/transfer_function.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string text(reinterpret_cast<const char*>(data) + 1, size - 1);
  switch (data[0] % 3) {
    case 0:
      (void)atmo::volume::TransferFunction::parse(text, 0.0, 1.0, "fuzz.json");
      break;
    case 1:
      (void)atmo::film::parseCameraPath(text, "fuzz.json");
      break;
    default: {
      static const auto file = atmo::fuzz::scratch("overlay.geojson");
      atmo::fuzz::write(file, data + 1, size - 1);
      (void)atmo::globe::readGeoJson(file.string());
    }
  }
  return 0;
}
