atmo_add_module(io
  SOURCES src/atomic_file.cpp src/image.cpp src/canvas.cpp
  PUBLIC_DEPS atmo::core
  PRIVATE_DEPS atmo::stb fmt::fmt)
