atmo_add_module(globe
  SOURCES src/gbuffer.cpp src/sphere_pass.cpp
  PUBLIC_DEPS atmo::gl atmo::geo)
