# film: camera paths for recordings (the path file, its interpolation), no GL.
atmo_add_module(film
  SOURCES src/camera_path.cpp src/interpolation.cpp
  PUBLIC_DEPS atmo::geo atmo::core glm::glm
  PRIVATE_DEPS fmt::fmt nlohmann_json::nlohmann_json)
