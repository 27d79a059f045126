atmo_add_module(core SOURCES src/result.cpp src/parse.cpp PUBLIC_DEPS fmt::fmt)
