find_package(Catch2 2 REQUIRED)
find_package(GDAL REQUIRED)
include(Catch)

# One Catch2 binary per engine module (tests mirror engine/), plus the CLI tests.
function(atmo_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS;LABELS;ENV" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE Catch2::Catch2WithMain ${ARG_DEPS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/support)
  atmo_target_settings(${name})
  # ctest runs each test case by its name: a name holding ';' or '[' breaks CMake's list of
  # names (the cases after it once ran as "No tests ran", exit 0), so --warn NoTests makes a
  # test command that matches nothing fail.
  catch_discover_tests(${name} EXTRA_ARGS --warn NoTests PROPERTIES LABELS "${ARG_LABELS}"
                       ENVIRONMENT "ATMOGLOBE_SHADER_DIR=${PROJECT_SOURCE_DIR}/shaders;${ARG_ENV}")
endfunction()

atmo_add_test(test_core SOURCES core/test_parse.cpp DEPS atmo::core LABELS cpu)
atmo_add_test(test_geo SOURCES geo/test_earth.cpp geo/test_extent.cpp geo/test_camera.cpp
              geo/test_map_projection.cpp geo/test_grid_rotation.cpp geo/test_lattice.cpp
              DEPS atmo::geo LABELS cpu)
atmo_add_test(test_io SOURCES io/test_image.cpp DEPS atmo::io LABELS cpu)
find_package(ZLIB REQUIRED)
find_package(netCDF REQUIRED)
# The readers' hard and bad inputs again under AddressSanitizer + UBSan.
atmo_add_test(test_data_asan SOURCES data/test_isabel_raw.cpp data/test_netcdf.cpp
              data/test_corruption.cpp data/test_wrf.cpp
              DEPS atmo_data_asan ZLIB::ZLIB netCDF::netcdf LABELS cpu asan
              # A corrupted header can make NetCDF-C ask for ~80 GB; like plain malloc, the
              # sanitizer's allocator must then return null (NetCDF reports NC_ENOMEM).
              ENV "ASAN_OPTIONS=allocator_may_return_null=1")
target_compile_definitions(test_data_asan PRIVATE
  ATMO_NETCDF_CDL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/netcdf"
  ATMO_WRF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/wrf")
atmo_add_test(test_data SOURCES data/test_synthetic.cpp data/test_isabel_raw.cpp
              data/test_netcdf.cpp data/test_step_cache.cpp data/test_corruption.cpp
              data/test_wrf.cpp data/test_levels.cpp data/test_surface_grid.cpp
              DEPS atmo::data ZLIB::ZLIB netCDF::netcdf LABELS cpu)
target_compile_definitions(test_data PRIVATE
  ATMO_NETCDF_CDL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/netcdf"
  ATMO_WRF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/wrf")
atmo_add_test(test_gl SOURCES gl/test_context.cpp gl/test_shader.cpp gl/test_objects.cpp
              DEPS atmo::gl LABELS gpu)
target_compile_definitions(test_gl PRIVATE ATMO_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/gl/data")
atmo_add_test(test_scene SOURCES scene/test_layers.cpp scene/test_globe_render.cpp
              scene/test_terrain_render.cpp scene/test_field_render.cpp
              scene/test_raster_render.cpp scene/test_model_render.cpp
              DEPS atmo::scene GDAL::GDAL nlohmann_json::nlohmann_json LABELS gpu)
atmo_add_test(test_volume_core SOURCES volume/test_volume_core.cpp volume/test_section_core.cpp volume/test_memory_plan.cpp
              volume/test_level_choice.cpp volume/test_transfer_defaults.cpp volume/test_bricks.cpp
              volume/test_page_refinement.cpp
              DEPS atmo::volume_core LABELS cpu)
atmo_add_test(test_volume SOURCES volume/test_hard_cases.cpp volume/test_stability.cpp
  volume/test_isosurface.cpp volume/test_slice.cpp volume/test_section.cpp
  volume/test_wrf_render.cpp volume/test_volume_texture.cpp volume/test_bricks_render.cpp
  volume/test_rotated_render.cpp
  volume/test_lattice_render.cpp
  volume/test_columns_render.cpp volume/test_translucent.cpp
              DEPS atmo::scene atmo::reference atmo::data atmo::bench LABELS gpu)
target_compile_definitions(test_volume PRIVATE ATMO_WRF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/wrf")
atmo_add_test(test_app SOURCES app/test_cli.cpp app/test_legend.cpp app/test_fields.cpp app/test_time_option.cpp
              app/test_samples.cpp app/test_defaults.cpp app/test_imagery.cpp app/test_models.cpp
              app/test_bricks_cli.cpp app/test_rotated_cli.cpp app/test_cf_planes_cli.cpp
              app/test_trace_cli.cpp
              DEPS atmo::io atmo::geo nlohmann_json::nlohmann_json GDAL::GDAL netCDF::netcdf
              LABELS cli)
target_compile_definitions(test_app PRIVATE
  ATMOGLOBE_EXE="$<TARGET_FILE:atmoglobe>" ATMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_app atmoglobe)
atmo_add_test(test_globe_core SOURCES globe/test_terrain.cpp globe/test_vectors.cpp
              globe/test_culling.cpp globe/test_raster.cpp globe/test_model.cpp
              DEPS atmo::globe_core atmo::data GDAL::GDAL nlohmann_json::nlohmann_json LABELS cpu)
atmo_add_test(test_reference SOURCES reference/test_compare.cpp reference/test_probe.cpp
              reference/test_window.cpp reference/test_cf_planes.cpp
              DEPS atmo::reference atmo::data netCDF::netcdf LABELS cpu)
target_compile_definitions(test_reference PRIVATE
  ATMO_WRF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/wrf"
  ATMO_NETCDF_CDL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/netcdf")
atmo_add_test(test_flow SOURCES flow/test_trace.cpp flow/test_data_wind.cpp flow/test_tubes.cpp flow/test_barbs.cpp
              DEPS atmo::flow atmo::data netCDF::netcdf LABELS cpu)
target_compile_definitions(test_flow PRIVATE ATMO_WRF_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data/wrf")
atmo_add_test(test_film SOURCES film/test_camera_path.cpp DEPS atmo::film LABELS cpu)
atmo_add_test(test_bench_core SOURCES bench/test_bench_core.cpp DEPS atmo::bench_core LABELS cpu)
# The bad-input catalogue runs the executable (docs/RELIABILITY.md).
atmo_add_test(test_bad_inputs SOURCES bad_inputs/test_bad_inputs.cpp LABELS cli)
target_compile_definitions(test_bad_inputs PRIVATE
  ATMOGLOBE_EXE="$<TARGET_FILE:atmoglobe>" ATMO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(test_bad_inputs atmoglobe)

# Issue 15's cluster test: a one-node Slurm cluster (munge, slurmctld, slurmd in a temporary
# folder) renders a stretch of the bundled path as a job array plus the encode job, and the
# frames must equal a single-process run. Alone: it brings up daemons and uses both cores.
add_test(NAME slurm_record_array
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/film/slurm_cluster.sh $<TARGET_FILE:atmoglobe>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(slurm_record_array PROPERTIES LABELS "slurm;app" RUN_SERIAL TRUE TIMEOUT 300)

# Issue 15's path editor, driven through the X server (xdotool) under scripts/test.sh's Xvfb:
# add keys, save, delete, load, play. Alone: its clicks must land on the frame it measured.
add_test(NAME path_editor_xvfb
         COMMAND python3 ${CMAKE_CURRENT_SOURCE_DIR}/app/path_editor_xvfb.py $<TARGET_FILE:atmoglobe>)
set_tests_properties(path_editor_xvfb PROPERTIES LABELS "cli;window" RUN_SERIAL TRUE TIMEOUT 900)

# After every atmo_add_test: the discovered cases that must run alone (tests/serial_cases.cmake).
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/serial_cases.cmake)
