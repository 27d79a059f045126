find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
atmo_add_module(data
  SOURCES src/dataset.cpp src/synthetic.cpp src/isabel_raw.cpp
  PUBLIC_DEPS atmo::core atmo::geo
  PRIVATE_DEPS atmo::io TBB::tbb ZLIB::ZLIB fmt::fmt)
