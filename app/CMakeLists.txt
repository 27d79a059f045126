# The executable by role (docs/ARCHITECTURE.md, "app/"): cli/ parses and checks what comes from
# outside and reports errors, commands/ holds one file per command, viewer/ the window.
add_executable(atmoglobe
  main.cpp
  cli/options.cpp cli/volume_options.cpp cli/globe_options.cpp cli/outputs.cpp cli/view_state.cpp
  cli/stats.cpp cli/report.cpp cli/command_line.cpp cli/points.cpp cli/lines_options.cpp
  commands/commands.cpp commands/view.cpp commands/render.cpp commands/info.cpp commands/make_isabel.cpp commands/make_global.cpp commands/progress.cpp commands/cache.cpp commands/bench.cpp commands/bench_interactive.cpp
  commands/probe.cpp commands/section.cpp commands/trace.cpp commands/record.cpp commands/encoder.cpp commands/headless.cpp
  commands/child_process.cpp commands/legend.cpp
  viewer/window.cpp viewer/session.cpp viewer/camera_controller.cpp viewer/path_editor.cpp
  viewer/ui_map.cpp viewer/panel/widgets.cpp
  viewer/panel/data.cpp viewer/panel/time.cpp viewer/panel/view.cpp viewer/panel/rendering.cpp viewer/panel/stats.cpp
  viewer/panel/field.cpp viewer/panel/models.cpp viewer/panel/wind.cpp)
target_include_directories(atmoglobe PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(atmoglobe PRIVATE
  atmo::scene atmo::bench atmo::reference atmo::flow atmo::data atmo::film CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json
  glfw atmo::imgui)
atmo_target_settings(atmoglobe)
# GLFW must not pull in GL headers: the engine owns GL, ImGui's backend has its own loader.
target_compile_definitions(atmoglobe PRIVATE GLFW_INCLUDE_NONE
  # The exploration benchmark's real WRF field (tests/data/wrf/README.md: source and licence).
  ATMO_WRF_SAMPLE="${PROJECT_SOURCE_DIR}/tests/data/wrf/katrina_mercator_d02.nc"
  # The interactive benchmark's fixed flight.
  ATMO_BUNDLED_PATH="${PROJECT_SOURCE_DIR}/assets/paths/isabel_eye.json")
set_target_properties(atmoglobe PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
# The app's files share their heavy headers (CLI11, spdlog, the scene): compiled in batches of
# eight, each parses them once. Measured on a fresh clone (2 cores): the executable's build
# from 277 s to 181 s, most of scripts/run.sh's first run (docs/DEVELOPING.md).
set_target_properties(atmoglobe PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
