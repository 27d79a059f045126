# The CPU reference shares geo, data and the GL-free volume definitions, and no GL code.
find_package(TBB REQUIRED)
atmo_add_module(reference
  SOURCES src/reference_renderer.cpp src/compare.cpp src/section_samples.cpp
  PUBLIC_DEPS atmo::volume_core atmo::geo atmo::io
  PRIVATE_DEPS TBB::tbb fmt::fmt)
