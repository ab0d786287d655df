add_executable(groundstar
  groundstar/main.cpp
  groundstar/mission.cpp
  groundstar/plan_json.cpp
  groundstar/plan_command.cpp
  groundstar/bench_command.cpp
  groundstar/bench_sim.cpp
  groundstar/bench_scale.cpp
  groundstar/bench_levels.cpp
  groundstar/output.cpp
  groundstar/report_json.cpp
  groundstar/sim_command.cpp
  groundstar/calibrate_command.cpp
  groundstar/validate_command.cpp
  groundstar/render_command.cpp
  groundstar/bench_render.cpp
  groundstar/sweep_spec.cpp
  groundstar/sweep_run.cpp
  groundstar/sweep_results.cpp
  groundstar/sweep_plots.cpp
)
target_include_directories(groundstar PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/groundstar)
target_link_libraries(groundstar PRIVATE groundstar::render groundstar::sim groundstar::planner groundstar::worlds groundstar::vehicles
                                         groundstar::yaml groundstar::runtime
                                         CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
groundstar_warnings(groundstar)

# Built-in sweeps are the YAML files in groundstar/sweeps/, compiled in (as the vehicles are).
set(GS_SWEEP_FILES penalty-study held-out penalty-soft paper-alpha)
set(GS_EMBED "")
foreach(name ${GS_SWEEP_FILES})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/groundstar/sweeps/${name}.yaml content)
  string(APPEND GS_EMBED "  {\"${name}\", R\"gsyaml(${content})gsyaml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS groundstar/sweeps/${name}.yaml)
endforeach()
configure_file(groundstar/builtin_sweeps.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_sweeps.cpp @ONLY)
target_sources(groundstar PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/builtin_sweeps.cpp)
install(TARGETS groundstar RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
