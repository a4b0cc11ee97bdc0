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
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 CONFIG REQUIRED)
find_package(Threads REQUIRED)

# The library: everything under src/, public headers under include/uavrelay/.
file(GLOB_RECURSE UAVRELAY_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(uavrelay STATIC ${UAVRELAY_SOURCES})
add_library(uavrelay::uavrelay ALIAS uavrelay)
target_include_directories(uavrelay
  PUBLIC  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_compile_options(uavrelay PRIVATE -Wall -Wextra)
# Ipopt and nlohmann_json are private dependencies: no public header includes them.
target_link_libraries(uavrelay PUBLIC Threads::Threads PRIVATE nlohmann_json::nlohmann_json PkgConfig::IPOPT)

# The thin command-line tool.
file(GLOB UAVRELAY_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/app/*.cpp)
add_executable(uavrelay_cli ${UAVRELAY_APP_SOURCES})
set_target_properties(uavrelay_cli PROPERTIES OUTPUT_NAME uavrelay RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
target_compile_options(uavrelay_cli PRIVATE -Wall -Wextra)
target_link_libraries(uavrelay_cli PRIVATE uavrelay)
target_link_libraries(uavrelay_cli PRIVATE CLI11::CLI11 nlohmann_json::nlohmann_json)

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
