# libFuzzer targets (scripts/fuzz.sh builds and runs them; docs/RELIABILITY.md, "Fuzzing").
# Each reads one input per call and must neither crash, leak, hang nor trip a sanitizer.
function(atmo_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;INCLUDES" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
  target_include_directories(${name} PRIVATE ${ARG_INCLUDES})
  atmo_target_settings(${name})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/fuzz)
endfunction()

# The classic header validator reads engine/data's private header.
atmo_add_fuzzer(fuzz_classic_header SOURCES fuzz_classic_header.cpp DEPS atmo::data
                INCLUDES ${PROJECT_SOURCE_DIR}/engine/data/src)
atmo_add_fuzzer(fuzz_netcdf SOURCES fuzz_netcdf.cpp DEPS atmo::data)
# The same reader with each format's magic put in front of the input (fuzz_netcdf.cpp).
atmo_add_fuzzer(fuzz_netcdf_classic SOURCES fuzz_netcdf.cpp DEPS atmo::data)
target_compile_definitions(fuzz_netcdf_classic PRIVATE ATMO_FUZZ_FORMAT=1)
atmo_add_fuzzer(fuzz_netcdf4 SOURCES fuzz_netcdf.cpp DEPS atmo::data)
target_compile_definitions(fuzz_netcdf4 PRIVATE ATMO_FUZZ_FORMAT=4)
atmo_add_fuzzer(fuzz_isabel_raw SOURCES fuzz_isabel_raw.cpp DEPS atmo::data)
atmo_add_fuzzer(fuzz_json SOURCES fuzz_json.cpp
                DEPS atmo::volume_core atmo::film atmo::globe_core atmo::io)
atmo_add_fuzzer(fuzz_gltf SOURCES fuzz_gltf.cpp DEPS atmo::globe_core)
# View state files through the app's own reader and option validation (not a library: the
# app's sources are built into the target). Not in scripts/test.sh's short run: it builds most
# of the engine instrumented, which CI's time does not allow; scripts/fuzz.sh runs it.
atmo_add_fuzzer(fuzz_view_state SOURCES fuzz_view_state.cpp
                ${PROJECT_SOURCE_DIR}/app/cli/view_state.cpp ${PROJECT_SOURCE_DIR}/app/cli/options.cpp
                ${PROJECT_SOURCE_DIR}/app/cli/globe_options.cpp ${PROJECT_SOURCE_DIR}/app/cli/volume_options.cpp
                DEPS atmo::scene atmo::data atmo::film CLI11::CLI11 spdlog::spdlog fmt::fmt
                     nlohmann_json::nlohmann_json
                INCLUDES ${PROJECT_SOURCE_DIR}/app)
