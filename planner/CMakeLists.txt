add_library(groundstar_planner
  src/footprint.cpp
  src/octree.cpp
  src/octree_sparse.cpp
  src/graphs.cpp
  src/drape.cpp
  src/params.cpp
  src/planning_map.cpp
  src/planner.cpp
  src/hierarchical.cpp
  src/check.cpp
  src/body.cpp
  src/body_sweep.cpp
  src/heading.cpp
)
add_library(groundstar::planner ALIAS groundstar_planner)
target_include_directories(groundstar_planner PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groundstar_planner PUBLIC groundstar::worlds groundstar::vehicles
                                         PUBLIC groundstar::runtime PRIVATE groundstar::yaml)
groundstar_warnings(groundstar_planner)
groundstar_install(groundstar_planner planner)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
