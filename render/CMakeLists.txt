# Off-screen rendering: figures, replay videos, elevation profiles. OpenGL comes through an
# off-screen context (OSMesa today, behind OffscreenContext) and is linked PRIVATE: no GL
# header appears in a public header. PNG through libpng; video through the ffmpeg program.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBPNG REQUIRED IMPORTED_TARGET libpng)
find_package(Threads REQUIRED)

add_library(groundstar_render
  src/camera.cpp
  src/chart.cpp
  src/font.cpp
  src/gl_loader.cpp
  src/image.cpp
  src/osmesa_context.cpp
  src/profile.cpp
  src/renderer.cpp
  src/replay_player.cpp
  src/replay_render.cpp
  src/scene.cpp
  src/video.cpp
)
add_library(groundstar::render ALIAS groundstar_render)
target_include_directories(groundstar_render PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                             PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(groundstar_render PUBLIC groundstar::sim groundstar::planner groundstar::worlds
                                        PRIVATE PkgConfig::OSMESA PkgConfig::LIBPNG Threads::Threads)
groundstar_warnings(groundstar_render)
groundstar_install(groundstar_render render)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
