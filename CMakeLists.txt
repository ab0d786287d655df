cmake_minimum_required(VERSION 3.25)
project(groundstar VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# Release is -O2, as the benchmarks are measured (CMake's default is -O3, which compiles
# slower and did not run the planners faster here).
string(REPLACE "-O3" "-O2" CMAKE_CXX_FLAGS_RELEASE "${CMAKE_CXX_FLAGS_RELEASE}")

option(GROUNDSTAR_BUILD_TESTS "Build the GoogleTest suite" ON)
option(GROUNDSTAR_SANITIZE "Build with ASan + UBSan" OFF)
option(GROUNDSTAR_PYTHON "Build the Python module (pybind11) and its tests" ON)
option(GROUNDSTAR_FUZZ "Build the libFuzzer targets in tests/fuzz (clang; `make fuzz`)" OFF)

include(cmake/Warnings.cmake)
include(cmake/Install.cmake)
if(GROUNDSTAR_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(GROUNDSTAR_FUZZ)
  # Coverage instrumentation everywhere; the fuzz targets link the libFuzzer runtime.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(assimp REQUIRED)
find_package(octomap REQUIRED)
find_package(GDAL CONFIG REQUIRED)
find_package(CLI11 REQUIRED)
find_package(spdlog REQUIRED)
find_package(PkgConfig REQUIRED)

add_subdirectory(common)
add_subdirectory(worlds)
add_subdirectory(vehicles)
add_subdirectory(planner)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(experiment)
add_subdirectory(apps)
# Instrumented builds (sanitizers, fuzzing) leave the module out: Python would need their runtime.
if(GROUNDSTAR_PYTHON AND NOT GROUNDSTAR_SANITIZE AND NOT GROUNDSTAR_FUZZ)
  add_subdirectory(python)
endif()
groundstar_install_package()

if(GROUNDSTAR_SANITIZE)
  # The tests spend their time in the subsystem libraries, the compiler in the CLI and the
  # tests (JSON, CLI11): the libraries get ASan's recommended -O1, the rest stays at -O0.
  # Measured on 2 cores: suite 264 s (392 s all at -O0), build 8.8 min (13.2 all at -O1).
  foreach(lib groundstar_runtime groundstar_files groundstar_yaml groundstar_worlds groundstar_vehicles
              groundstar_planner groundstar_sim groundstar_render groundstar_experiment)
    target_compile_options(${lib} PRIVATE $<$<CONFIG:Debug>:-O1>)
  endforeach()
endif()

if(GROUNDSTAR_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
  add_subdirectory(examples/cpp)
endif()

if(GROUNDSTAR_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_subdirectory(bench)
endif()
