# Bullet in double precision (Debian's bullet-float64): worlds span kilometres and runs must
# be bit-for-bit repeatable; linked PRIVATE, never seen in public headers.
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet-float64)

add_library(groundstar_sim
  src/physics_world.cpp
  src/skid_steer.cpp
  src/controller.cpp
  src/simulation.cpp
  src/turn_trial.cpp
  src/tracking_trial.cpp
  src/replay.cpp
  src/sim_params.cpp
  src/calibration.cpp
)
add_library(groundstar::sim ALIAS groundstar_sim)
target_include_directories(groundstar_sim PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                          PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(groundstar_sim PUBLIC groundstar::planner groundstar::worlds
                                            groundstar::vehicles
                                     PRIVATE PkgConfig::BULLET nlohmann_json::nlohmann_json
                                             groundstar::yaml)
groundstar_warnings(groundstar_sim)
groundstar_install(groundstar_sim sim)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
