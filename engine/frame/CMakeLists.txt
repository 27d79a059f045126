# frame: what every pass of one frame shares: the G-buffer targets and the camera's uniform block.
# globe and volume both draw with it; neither reaches into the other for it.
atmo_add_module(frame
  SOURCES src/gbuffer.cpp src/camera_block.cpp src/translucent_layers.cpp
  PUBLIC_DEPS atmo::gl atmo::geo atmo::core glm::glm)
