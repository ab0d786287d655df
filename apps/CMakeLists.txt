add_executable(groundstar
  groundstar/main.cpp
  groundstar/mission.cpp
  groundstar/plan_command.cpp
  groundstar/bench_command.cpp
  groundstar/bench_sim.cpp
  groundstar/bench_scale.cpp
  groundstar/bench_levels.cpp
  groundstar/bench_cloud.cpp
  groundstar/bench_octomap.cpp
  groundstar/sim_command.cpp
  groundstar/calibrate_command.cpp
  groundstar/validate_command.cpp
  groundstar/render_command.cpp
  groundstar/bench_render.cpp
  groundstar/sweep_command.cpp
  groundstar/export_command.cpp
)
target_include_directories(groundstar PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/groundstar)
target_link_libraries(groundstar PRIVATE groundstar::experiment groundstar::render groundstar::sim groundstar::planner groundstar::worlds groundstar::vehicles
                                         groundstar::yaml groundstar::runtime
                                         CLI11::CLI11 nlohmann_json::nlohmann_json spdlog::spdlog)
groundstar_warnings(groundstar)

install(TARGETS groundstar RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
