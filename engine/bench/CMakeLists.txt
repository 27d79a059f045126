# bench_core: the benchmark's configurations (the label codec) and its report (CSV, summary,
# Pareto front, plots' data), no GL. bench: the protocol (which workloads a suite runs) and its run
# on a GL device.
atmo_add_module(bench_core
  SOURCES src/configuration.cpp src/report.cpp
  PUBLIC_DEPS atmo::volume_core atmo::reference atmo::core
  PRIVATE_DEPS fmt::fmt)
atmo_add_module(bench
  SOURCES src/runner.cpp src/protocol.cpp src/measuring.cpp src/scale.cpp
  PUBLIC_DEPS atmo::bench_core atmo::scene atmo::volume atmo::gl
  PRIVATE_DEPS fmt::fmt spdlog::spdlog)
