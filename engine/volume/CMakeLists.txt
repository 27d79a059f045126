find_package(TBB REQUIRED)
# volume_core: what both renderers share (no GL): prepared volumes, transfer functions, the mesh.
atmo_add_module(volume_core
  SOURCES src/prepared_volume.cpp src/transfer_function.cpp src/bounding_mesh.cpp src/axis_map.cpp
          src/cartesian.cpp src/preintegration.cpp src/ray_cast_settings.cpp
          src/volume_source.cpp src/transfer_defaults.cpp src/step_stream.cpp src/step_delivery.cpp src/isosurface.cpp src/section.cpp src/slice.cpp
          src/memory_plan.cpp src/level_choice.cpp src/field_source.cpp src/bricks.cpp src/page_refinement.cpp
  PUBLIC_DEPS atmo::data atmo::geo glm::glm
  PRIVATE_DEPS atmo::io fmt::fmt nlohmann_json::nlohmann_json TBB::tbb)
# volume: the GPU side (spherical volume texture, ray caster).
atmo_add_module(volume
  SOURCES src/volume_texture.cpp src/ray_caster.cpp src/brick_pool.cpp
  PUBLIC_DEPS atmo::volume_core atmo::frame atmo::gl
  PRIVATE_DEPS fmt::fmt TBB::tbb)
