# flow: streamlines and trajectories through the data's wind (no GL): the integrator, the wind
# sampled as the renderers sample (reference::Probe), seeds, and the lines as a table.
find_package(TBB REQUIRED)
atmo_add_module(flow
  SOURCES src/trace.cpp src/analytic_wind.cpp src/data_wind.cpp src/seeds.cpp src/tubes.cpp src/barbs.cpp
  PUBLIC_DEPS atmo::reference atmo::globe_core atmo::data atmo::geo atmo::core glm::glm
  PRIVATE_DEPS atmo::volume_core atmo::io TBB::tbb fmt::fmt)
