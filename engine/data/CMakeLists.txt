find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
find_package(netCDF REQUIRED)
atmo_add_module(data
  SOURCES src/dataset.cpp src/synthetic.cpp src/isabel_raw.cpp src/netcdf_reader.cpp src/classic_header.cpp src/time_step_cache.cpp
  PUBLIC_DEPS atmo::core atmo::geo
  PRIVATE_DEPS atmo::io TBB::tbb ZLIB::ZLIB netCDF::netcdf fmt::fmt Threads::Threads)
