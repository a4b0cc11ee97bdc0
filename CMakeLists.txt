cmake_minimum_required(VERSION 3.16)
project(uavrelay VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")

option(UAVRELAY_BUILD_TESTS "Build the tests" ON)
option(UAVRELAY_BUILD_BENCH "Build the benchmarks" ON)
option(UAVRELAY_BUILD_EXAMPLES "Build the examples" ON)

find_package(PkgConfig REQUIRED)
pkg_check_modules(IPOPT REQUIRED IMPORTED_TARGET ipopt)
pkg_check_modules(CBC REQUIRED IMPORTED_TARGET cbc)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)
# SuiteSparse AMD + LDL: the sparse LDL^T of the interior-point backend (Debian libsuitesparse-dev).
find_path(SUITESPARSE_INCLUDE_DIR ldl.h PATH_SUFFIXES suitesparse REQUIRED)
include(cmake/uavrelayLinkDependencies.cmake)  # uavrelay_deps::ldl, uavrelay_deps::amd

# The Python module (docs/PYTHON.md), for Debian's /usr/bin/python3 unless Python_EXECUTABLE
# names another interpreter (a pyenv python3 on PATH would otherwise be found first). ON when
# pybind11 and that Python's headers are found.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "Python interpreter of the uavrelay module")
endif()
# Python is looked for first: pybind11 alone would insist on it (REQUIRED).
set(PYBIND11_FINDPYTHON ON)
find_package(Python 3.6 COMPONENTS Interpreter Development.Module QUIET)
set(UAVRELAY_PYTHON_DEFAULT OFF)
if(Python_FOUND)
  find_package(pybind11 CONFIG QUIET)
  if(pybind11_FOUND)
    set(UAVRELAY_PYTHON_DEFAULT ON)
  endif()
endif()
option(UAVRELAY_BUILD_PYTHON "Build the Python module (build/python/uavrelay)" ${UAVRELAY_PYTHON_DEFAULT})

# The library: everything under src/, public headers under include/uavrelay/.
include(cmake/EmbedViewTemplate.cmake)
file(GLOB_RECURSE UAVRELAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(uavrelay STATIC ${UAVRELAY_SOURCES})
add_library(uavrelay::uavrelay ALIAS uavrelay)
target_include_directories(uavrelay
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${UAVRELAY_GENERATED_DIR})
target_compile_options(uavrelay PRIVATE -Wall -Wextra)
# Ipopt, CBC, SuiteSparse and nlohmann_json are private dependencies: no public header
# includes them.
target_include_directories(uavrelay SYSTEM PRIVATE ${SUITESPARSE_INCLUDE_DIR})
target_link_libraries(uavrelay PUBLIC Threads::Threads
  PRIVATE nlohmann_json::nlohmann_json PkgConfig::IPOPT PkgConfig::CBC uavrelay_deps::ldl uavrelay_deps::amd)
# The Python extension is a shared object that links the library in.
if(UAVRELAY_BUILD_PYTHON)
  set_target_properties(uavrelay PROPERTIES POSITION_INDEPENDENT_CODE ON)
endif()

# The thin command-line tool.
file(GLOB UAVRELAY_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(uavrelay_cli ${UAVRELAY_APP_SOURCES})
set_target_properties(uavrelay_cli PROPERTIES OUTPUT_NAME uavrelay RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(uavrelay_cli PRIVATE -Wall -Wextra)
target_link_libraries(uavrelay_cli PRIVATE uavrelay)
target_link_libraries(uavrelay_cli PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)

include(cmake/Install.cmake)

if(UAVRELAY_BUILD_PYTHON)
  if(NOT pybind11_FOUND)
    message(FATAL_ERROR "UAVRELAY_BUILD_PYTHON needs pybind11 and the headers of ${Python_EXECUTABLE} "
                        "(Debian: pybind11-dev python3-dev, see scripts/install-deps.sh)")
  endif()
  add_subdirectory(python)
endif()
if(UAVRELAY_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(UAVRELAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(UAVRELAY_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench)
  endif()
endif()
