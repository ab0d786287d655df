# Header-only value types shared by every subsystem (errors, geometry).
add_library(groundstar_common INTERFACE)
add_library(groundstar::common ALIAS groundstar_common)
target_include_directories(groundstar_common INTERFACE $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groundstar_common INTERFACE Eigen3::Eigen)

# Reading files safely: what is at a path, a world's reach, one-line echoes of values.
add_library(groundstar_files STATIC src/files.cpp)
add_library(groundstar::files ALIAS groundstar_files)
target_include_directories(groundstar_files PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groundstar_files PUBLIC groundstar_common)
groundstar_warnings(groundstar_files)

# YAML field readers with user-facing error messages. Internal: linked PRIVATE.
add_library(groundstar_yaml STATIC src/yaml_fields.cpp)
add_library(groundstar::yaml ALIAS groundstar_yaml)
target_include_directories(groundstar_yaml PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groundstar_yaml PUBLIC yaml-cpp groundstar_common groundstar_files)
groundstar_warnings(groundstar_yaml)

# Runtime helpers for long runs: progress on stderr, a parallel loop, memory use, output files.
find_package(Threads REQUIRED)
add_library(groundstar_runtime STATIC src/progress.cpp src/resources.cpp src/parallel.cpp
                                      src/temp_files.cpp src/output_files.cpp)
add_library(groundstar::runtime ALIAS groundstar_runtime)
target_include_directories(groundstar_runtime PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(groundstar_runtime PUBLIC groundstar_common groundstar_files Threads::Threads)
groundstar_warnings(groundstar_runtime)
groundstar_install(groundstar_common common)
groundstar_install(groundstar_files files)
groundstar_install(groundstar_yaml yaml)
groundstar_install(groundstar_runtime runtime)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
