add_executable(atmoglobe
  main.cpp options.cpp stats.cpp cmd_render.cpp cmd_view.cpp cmd_data.cpp cmd_bench.cpp cmd_bench_interactive.cpp cmd_probe.cpp cmd_section.cpp cmd_record.cpp encoder.cpp path_editor.cpp ui_map.cpp volume_setup.cpp globe_setup.cpp view_state.cpp
  viewer_panel.cpp viewer_session.cpp camera_controller.cpp outputs.cpp)
target_link_libraries(atmoglobe PRIVATE
  atmo::scene atmo::bench atmo::reference atmo::data atmo::film CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json
  glfw atmo::imgui)
atmo_target_settings(atmoglobe)
# GLFW must not pull in GL headers: the engine owns GL, ImGui's backend has its own loader.
target_compile_definitions(atmoglobe PRIVATE GLFW_INCLUDE_NONE
  # The exploration benchmark's real WRF field (tests/data/wrf/README.md: source and licence).
  ATMO_WRF_SAMPLE="${PROJECT_SOURCE_DIR}/tests/data/wrf/katrina_mercator_d02.nc"
  # The interactive benchmark's fixed flight.
  ATMO_BUNDLED_PATH="${PROJECT_SOURCE_DIR}/assets/paths/isabel_eye.json")
set_target_properties(atmoglobe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
