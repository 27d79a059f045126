# The CPU reference shares geo, data, the GL-free volume definitions and the models (globe_core),
# and no GL code.
find_package(TBB REQUIRED)
atmo_add_module(reference
  SOURCES src/reference_renderer.cpp src/compare.cpp src/section_samples.cpp
          src/model_hits.cpp
  PUBLIC_DEPS atmo::volume_core atmo::geo atmo::io atmo::globe_core
  PRIVATE_DEPS TBB::tbb fmt::fmt)
