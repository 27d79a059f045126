# globe_core: the globe's data and geometry without GL (heightfield, tile quadtree and meshes,
# vector overlays, label placement).
find_package(TBB REQUIRED)
find_package(netCDF REQUIRED)
find_package(TinyGLTF REQUIRED)
atmo_add_module(globe_core
  SOURCES src/heightfield.cpp src/terrain.cpp src/tile_cache.cpp src/vectors.cpp src/labels.cpp
          src/culling.cpp src/line_cells.cpp src/imagery_tiles.cpp src/model.cpp
  PUBLIC_DEPS atmo::geo atmo::core atmo::io glm::glm
  PRIVATE_DEPS atmo::data TBB::tbb fmt::fmt Threads::Threads netCDF::netcdf
               nlohmann_json::nlohmann_json TinyGLTF::TinyGLTF atmo::stb)
# globe: pass 1 (G-buffer, sphere, terrain with a 2D field over it, overlays).
atmo_add_module(globe
  SOURCES src/sphere_pass.cpp src/terrain_pass.cpp src/line_pass.cpp
          src/label_pass.cpp src/field_layer.cpp src/model_pass.cpp
  PUBLIC_DEPS atmo::globe_core atmo::frame atmo::gl atmo::geo atmo::io atmo::data
  PRIVATE_DEPS atmo::stb)
