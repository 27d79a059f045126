find_package(ZLIB REQUIRED)
find_package(GDAL REQUIRED)
atmo_add_module(io
  SOURCES src/atomic_file.cpp src/image.cpp src/canvas.cpp src/interrupt.cpp src/raster.cpp
  PUBLIC_DEPS atmo::core
  PRIVATE_DEPS atmo::stb fmt::fmt ZLIB::ZLIB GDAL::GDAL)
