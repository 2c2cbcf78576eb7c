cmake_minimum_required(VERSION 3.25)
project(dip_studio VERSION 0.1.0 LANGUAGES C CXX)

# DIP Studio: scene-aware motion synthesis with a diffusion implicit policy.
# dip/    the method (LibTorch, no GL)
# engine/ the world (scene, Embree geometry, navmesh, renderer; no LibTorch in headers)
# app/    the command-line tool and the studio
# tests/  doctest suites

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

option(DIP_WARNINGS_AS_ERRORS "Treat warnings in our code as errors" ON)
option(DIP_BUILD_TESTS "Build the doctest suites" ON)
option(DIP_BUILD_STUDIO "Build the OpenGL studio" ON)

include(cmake/warnings.cmake)

find_package(Torch REQUIRED)
find_package(embree 3 REQUIRED)
find_package(TinyGLTF REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(CLI11 QUIET)
find_package(PkgConfig REQUIRED)

# Where the program finds its shipped assets: next to the source tree by default, so a
# build directory works without an install step. DIP_ASSETS overrides it at run time.
set(DIP_ASSET_DIR "${CMAKE_SOURCE_DIR}/assets" CACHE PATH "Default assets directory")

add_subdirectory(dip)
add_subdirectory(engine)
add_subdirectory(app)

if(DIP_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
