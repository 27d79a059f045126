atmo_add_module(core SOURCES src/result.cpp PUBLIC_DEPS fmt::fmt)
