include(GoogleTest)

# gs_add_test(<name> SOURCES a.cpp ... LIBS lib ...): one GoogleTest binary, run by ctest.
function(gs_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PRIVATE
    GS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    GS_EXAMPLES_DIR="${PROJECT_SOURCE_DIR}/examples"
    GS_CLI_PATH="$<TARGET_FILE:groundstar>")
  groundstar_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endfunction()

gs_add_test(common_tests
  SOURCES common/progress_test.cpp common/parallel_test.cpp common/resources_test.cpp
          common/files_test.cpp common/contracts_test.cpp
  LIBS groundstar::runtime groundstar::files)
gs_add_test(worlds_tests
  SOURCES worlds/mesh_io_test.cpp worlds/primitives_test.cpp worlds/scene_test.cpp
          worlds/voxelizer_test.cpp worlds/builtin_scenes_test.cpp worlds/columns_test.cpp
          worlds/point_cloud_test.cpp worlds/octomap_test.cpp worlds/raster_test.cpp
  LIBS groundstar::worlds octomap GDAL::GDAL)
gs_add_test(vehicles_tests SOURCES vehicles/vehicle_test.cpp LIBS groundstar::vehicles)
gs_add_test(planner_tests
  SOURCES planner/surface_index_test.cpp planner/octree_test.cpp planner/search_test.cpp
          planner/drape_test.cpp planner/planner_test.cpp planner/mission_scenes_test.cpp
          planner/scale_test.cpp planner/check_test.cpp planner/footprint_test.cpp
          planner/body_test.cpp planner/body_sweep_test.cpp
          planner/heading_test.cpp
          planner/constraints_test.cpp planner/hierarchical_test.cpp
  LIBS groundstar::planner groundstar::worlds)
gs_add_test(cli_tests SOURCES apps/cli_test.cpp apps/calibrate_cli_test.cpp apps/sim_command_test.cpp
          apps/bad_inputs_test.cpp apps/bench_scale_test.cpp apps/sweep_test.cpp LIBS groundstar::common nlohmann_json::nlohmann_json)
add_dependencies(cli_tests groundstar)
gs_add_test(sim_tests
  SOURCES sim/simulation_test.cpp sim/replay_test.cpp sim/controller_test.cpp
          sim/calibration_test.cpp sim/physics_test.cpp sim/point_cloud_sim_test.cpp
  LIBS groundstar::sim)
gs_add_test(render_tests
  SOURCES render/render_test.cpp render/render_cli_test.cpp render/chart_test.cpp
  LIBS groundstar::render groundstar::worlds)
add_dependencies(render_tests groundstar)
# The sweep's plots against synthetic records (their header is the library's own).
gs_add_test(sweep_plots_tests
  SOURCES experiment/sweep_plots_test.cpp
  LIBS groundstar::experiment groundstar::render)
target_include_directories(sweep_plots_tests PRIVATE ${PROJECT_SOURCE_DIR}/experiment/src)

# The C++ examples (examples/cpp) run as documented, and build against the installed package.
add_test(NAME Examples.PlanAndDriveTheYard COMMAND plan_and_drive yard ugv-small)
add_test(NAME Examples.CustomWorldClimbsItsKerb COMMAND custom_world)
# The example cloud (a scan of step:0.05 written by `groundstar export`) plans and is driven.
add_test(NAME Examples.TheScannedStepIsDriven
         COMMAND groundstar sim ${PROJECT_SOURCE_DIR}/examples/clouds/step-scan.yaml -q)
# The example OctoMap (step:0.05 written by `groundstar export -o step-0.05.bt`) likewise.
add_test(NAME Examples.TheOctoMapStepIsDriven
         COMMAND groundstar sim ${PROJECT_SOURCE_DIR}/examples/octomaps/step-octomap.yaml -q)
# The example elevation raster (step:0.05 written by `groundstar export -o step-0.01.tif`) too.
add_test(NAME Examples.TheRasterStepIsDriven
         COMMAND groundstar sim ${PROJECT_SOURCE_DIR}/examples/rasters/step-dem.yaml -q)
set_tests_properties(Examples.PlanAndDriveTheYard Examples.CustomWorldClimbsItsKerb
                     Examples.TheScannedStepIsDriven Examples.TheOctoMapStepIsDriven
                     Examples.TheRasterStepIsDriven PROPERTIES TIMEOUT 300)
if(NOT GROUNDSTAR_SANITIZE)
  # An instrumented build's libraries need the sanitizer runtime the example does not link.
  add_test(NAME Install.ExamplesBuildAgainstTheInstalledPackage
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${PROJECT_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR}/examples/cpp ${CMAKE_CURRENT_BINARY_DIR}/install-test)
  set_tests_properties(Install.ExamplesBuildAgainstTheInstalledPackage PROPERTIES TIMEOUT 900)
endif()

# The Python module's tests (tests/python, pytest) against the module in build/python.
if(TARGET groundstar_python)
  add_test(NAME Python.Suite
           COMMAND ${GROUNDSTAR_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Suite PROPERTIES TIMEOUT 600
    ENVIRONMENT "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;GS_CLI=$<TARGET_FILE:groundstar>")
endif()
