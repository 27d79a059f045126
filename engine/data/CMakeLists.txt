find_package(TBB REQUIRED)
find_package(ZLIB REQUIRED)
find_package(netCDF REQUIRED)
# HDF5 directly for two calls: H5dont_atexit and H5Eset_auto2 (data/netcdf_lock.hpp).
find_package(HDF5 REQUIRED COMPONENTS C)
set(ATMO_DATA_SOURCES
  src/dataset.cpp src/synthetic.cpp src/isabel_raw.cpp src/netcdf_reader.cpp src/netcdf_common.cpp
  src/cf_units.cpp src/cf_grid_mapping.cpp src/netcdf_hybrid.cpp
  src/classic_header.cpp src/step_cache.cpp src/netcdf_writer.cpp src/track.cpp src/levels.cpp src/level_cache.cpp src/window.cpp src/synthetic_global.cpp
  src/netcdf_file.cpp src/section_file.cpp src/trajectory_file.cpp src/wrf_reader.cpp src/surface_grid.cpp src/rotated.cpp)
atmo_add_module(data
  SOURCES ${ATMO_DATA_SOURCES}
  PUBLIC_DEPS atmo::core atmo::geo
  PRIVATE_DEPS atmo::io TBB::tbb ZLIB::ZLIB netCDF::netcdf HDF5::HDF5 fmt::fmt spdlog::spdlog Threads::Threads)

# The readers again, built with AddressSanitizer and UBSan, for the bad-input tests.
if(ATMO_BUILD_TESTS)
  add_library(atmo_data_asan STATIC ${ATMO_DATA_SOURCES})
  target_include_directories(atmo_data_asan PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                            PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(atmo_data_asan PUBLIC atmo::core atmo::geo
    PRIVATE atmo::io TBB::tbb ZLIB::ZLIB netCDF::netcdf HDF5::HDF5 fmt::fmt spdlog::spdlog Threads::Threads)
  atmo_target_settings(atmo_data_asan)
  # Sanitizer instrumentation makes GCC 12 report -Wmaybe-uninitialized inside libstdc++'s
  # <regex> and <functional> (false positives in system headers); only these targets need it off.
  target_compile_options(atmo_data_asan PUBLIC -fsanitize=address,undefined -fno-omit-frame-pointer
                                               -Wno-maybe-uninitialized)
  target_link_options(atmo_data_asan PUBLIC -fsanitize=address,undefined)
endif()
