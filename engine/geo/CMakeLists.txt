atmo_add_module(geo
  SOURCES src/earth.cpp src/extent.cpp src/camera.cpp src/map_projection.cpp src/grid_rotation.cpp src/lattice.cpp
  PUBLIC_DEPS atmo::core glm::glm)
