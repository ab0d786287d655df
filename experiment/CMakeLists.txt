# Experiments: a mission as typed values (load, plan, drive), the JSON of every result, and
# sweeps (cases, workers, resume, shards, merge, results, plots). The CLI and the Python
# module are thin layers over it. nlohmann-json is public: the serializers return its values.
add_library(groundstar_experiment
  src/mission.cpp
  src/plan_json.cpp
  src/report_json.cpp
  src/sweep_spec.cpp
  src/sweep_run.cpp
  src/sweep_results.cpp
  src/sweep_plots.cpp
)
add_library(groundstar::experiment ALIAS groundstar_experiment)
target_include_directories(groundstar_experiment PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                                 PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(groundstar_experiment PUBLIC groundstar::sim groundstar::planner groundstar::worlds
                                                   groundstar::vehicles groundstar::runtime
                                                   nlohmann_json::nlohmann_json
                                            PRIVATE groundstar::render groundstar::yaml)
groundstar_warnings(groundstar_experiment)

# Built-in sweeps are the YAML files in sweeps/, compiled in (as the vehicles are).
set(GS_SWEEP_FILES penalty-study held-out penalty-soft paper-alpha)
set(GS_EMBED "")
foreach(name ${GS_SWEEP_FILES})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/sweeps/${name}.yaml content)
  string(APPEND GS_EMBED "  {\"${name}\", R\"gsyaml(${content})gsyaml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS sweeps/${name}.yaml)
endforeach()
configure_file(src/builtin_sweeps.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_sweeps.cpp @ONLY)
target_sources(groundstar_experiment PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_sweeps.cpp)

groundstar_install(groundstar_experiment experiment)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
