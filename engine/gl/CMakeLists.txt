atmo_add_module(gl
  SOURCES src/objects.cpp src/state.cpp src/context.cpp src/headless_context.cpp
          src/shader.cpp src/debug.cpp src/timer.cpp
  PUBLIC_DEPS atmo::core atmo::io glm::glm
  PRIVATE_DEPS atmo::glad spdlog::spdlog fmt::fmt)
# Where the shaders live when the program runs from the build tree; ATMOGLOBE_SHADER_DIR overrides.
target_compile_definitions(atmo_gl PRIVATE ATMO_SOURCE_SHADER_DIR="${PROJECT_SOURCE_DIR}/shaders")
