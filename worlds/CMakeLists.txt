add_library(groundstar_worlds
  src/mesh.cpp
  src/mesh_io.cpp
  src/point_cloud_io.cpp
  src/octomap_io.cpp
  src/raster_io.cpp
  src/primitives.cpp
  src/world.cpp
  src/scene.cpp
  src/builtin_scenes.cpp
  src/town_scene.cpp
  src/voxel_grid.cpp
  src/columns.cpp
  src/voxelizer.cpp
)
add_library(groundstar::worlds ALIAS groundstar_worlds)
target_include_directories(groundstar_worlds PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groundstar_worlds PUBLIC groundstar::common groundstar::files
                                        PRIVATE groundstar::yaml groundstar::runtime assimp::assimp octomap GDAL::GDAL)
# liboctomap's headers print progress on stderr unless NDEBUG (debug and sanitizer builds).
target_compile_definitions(groundstar_worlds PRIVATE OCTOMAP_NODEBUGOUT)
groundstar_warnings(groundstar_worlds)
groundstar_install(groundstar_worlds worlds)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
