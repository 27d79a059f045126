// glTF models (globe::loadGltf) on arbitrary bytes: the first byte picks the container (a .gltf
// JSON document or a .glb binary), the rest is the file. Each answers with a model or one
// error; an exception escaping, a crash, a hang, a leak or a sanitizer report is a failure.
// The file's URIs may name anything: the loader reads only regular files of a bounded size
// (engine/globe/src/model.cpp), and the scratch folder holds only this input.
#include <cstdint>
#include <string>

#include "atmoglobe/globe/model.hpp"
#include "fuzz_support.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  static const auto gltf = atmo::fuzz::scratch("model.gltf");
  static const auto glb = atmo::fuzz::scratch("model.glb");
  const auto& file = data[0] % 2 == 0 ? gltf : glb;
  atmo::fuzz::write(file, data + 1, size - 1);
  // A small triangle limit: a declared count over it is refused before anything is built.
  (void)atmo::globe::loadGltf(file.string(), 100000);
  return 0;
}
