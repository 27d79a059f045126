cmake_minimum_required(VERSION 3.25)
project(atmoglobe VERSION 0.1.0 LANGUAGES C CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(ATMO_BUILD_TESTS "Build the test suite" ON)
option(ATMO_ASAN "Build with AddressSanitizer and UBSan" OFF)
# libFuzzer targets (tests/fuzz, scripts/fuzz.sh): clang only; every library is built with the
# fuzzer's coverage instrumentation, AddressSanitizer and UBSan.
option(ATMO_FUZZ "Build the libFuzzer targets (clang)" OFF)
option(ATMO_WERROR "Warnings are errors (the fuzz build under clang turns it off)" ON)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
include(AtmoTarget)

find_package(PkgConfig REQUIRED)
find_package(glm REQUIRED)
find_package(spdlog REQUIRED)
find_package(fmt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)
find_package(glfw3 3.3 REQUIRED)

add_subdirectory(third_party)
add_subdirectory(engine)
add_subdirectory(app)

if(ATMO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(ATMO_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "ATMO_FUZZ needs clang (CXX=clang++): libFuzzer is clang's")
  endif()
  add_subdirectory(tests/fuzz)
endif()
