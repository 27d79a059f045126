atmo_add_module(core SOURCES src/result.cpp src/parse.cpp src/large_buffer.cpp src/process_memory.cpp PUBLIC_DEPS fmt::fmt)
# The shader interface both languages read (core/shader_interface.hpp includes
# shaders/common_bindings.glsl).
target_include_directories(atmo_core PUBLIC ${PROJECT_SOURCE_DIR}/shaders)
