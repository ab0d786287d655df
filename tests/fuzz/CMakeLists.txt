# libFuzzer targets (GROUNDSTAR_FUZZ=ON, clang). The whole build is compiled with
# -fsanitize=fuzzer-no-link,address,undefined (top-level CMakeLists.txt); each target links
# the fuzzer runtime. `make fuzz` builds them in build-fuzz and runs each for FUZZ_SECONDS.
function(gs_add_fuzzer name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  groundstar_warnings(${name})
endfunction()

gs_add_fuzzer(fuzz_scene SOURCES fuzz_scene.cpp LIBS groundstar::worlds)
gs_add_fuzzer(fuzz_mesh SOURCES fuzz_mesh.cpp LIBS groundstar::worlds)
# Point cloud files (PCD, PLY point sets, XYZ), their cells and the surface of those cells.
gs_add_fuzzer(fuzz_point_cloud SOURCES fuzz_point_cloud.cpp LIBS groundstar::worlds)
# OctoMap files (.bt, .ot), their cells and the round trip through liboctomap's writer.
gs_add_fuzzer(fuzz_octomap SOURCES fuzz_octomap.cpp LIBS groundstar::worlds)
gs_add_fuzzer(fuzz_replay SOURCES fuzz_replay.cpp LIBS groundstar::sim)
# The plan reader and the sweep-file parser live in the experiment library.
gs_add_fuzzer(fuzz_plan_json SOURCES fuzz_plan_json.cpp LIBS groundstar::experiment)
function(gs_add_sweep_fuzzer name source)
  gs_add_fuzzer(${name} SOURCES ${source} LIBS groundstar::experiment groundstar::yaml)
  # load_sweep_yaml (parsed YAML in) is the library's internal entry.
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/experiment/src)
endfunction()
gs_add_sweep_fuzzer(fuzz_sweep fuzz_sweep.cpp)
# Vehicle files, with the promises an accepted one makes.
gs_add_fuzzer(fuzz_vehicle SOURCES fuzz_vehicle.cpp LIBS groundstar::vehicles)
# Sweep case expansion: the cross product of fuzzed axes, checked case by case.
gs_add_sweep_fuzzer(fuzz_sweep_cases fuzz_sweep_cases.cpp)
