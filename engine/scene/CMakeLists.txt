atmo_add_module(scene
  SOURCES src/layers.cpp src/renderer.cpp
  PUBLIC_DEPS atmo::frame atmo::globe atmo::volume atmo::gl atmo::geo atmo::io
  PRIVATE_DEPS fmt::fmt spdlog::spdlog)
