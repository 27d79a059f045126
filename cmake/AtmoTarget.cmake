# One place that sets language standard, warnings and -Werror for every project target.
# Third-party glue targets (glad) do not use it: their generated code is not ours to police.
function(atmo_target_settings target)
  target_compile_features(${target} PUBLIC cxx_std_20)
  set_target_properties(${target} PROPERTIES CXX_EXTENSIONS OFF)
  target_compile_options(${target} PRIVATE
    -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Wno-sign-conversion
    -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual
    -Wnull-dereference -Wdouble-promotion -Wformat=2)
  if(ATMO_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  # GCC 12.2 (Debian 12) reports -Wrestrict on plain std::string concatenation at -O2, a known
  # false positive (GCC bug 105651, fixed in 13); with -Werror it would forbid `"a" + s`.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  # A double never becomes a float without a visible cast (docs/ARCHITECTURE.md, convention 5).
  target_compile_definitions(${target} PUBLIC GLM_FORCE_EXPLICIT_CTOR GLM_FORCE_XYZW_ONLY)
  if(ATMO_ASAN)
    # (-Wno-maybe-uninitialized: GCC 12's false positives inside libstdc++'s <regex> and
    # <functional> under the instrumentation, as for atmo_data_asan in engine/data.)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -Wno-maybe-uninitialized)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
  if(ATMO_FUZZ)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer-no-link,address,undefined
                                             -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# Engine module: public headers in include/, sources in src/.
function(atmo_add_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  add_library(atmo_${name} STATIC ${ARG_SOURCES})
  add_library(atmo::${name} ALIAS atmo_${name})
  target_include_directories(atmo_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
  target_link_libraries(atmo_${name} PUBLIC ${ARG_PUBLIC_DEPS} PRIVATE ${ARG_PRIVATE_DEPS})
  atmo_target_settings(atmo_${name})
endfunction()
