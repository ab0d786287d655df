# Built-in vehicles are the YAML files in data/, compiled in so the binary needs no data dir.
set(GS_VEHICLE_FILES paper-robot ugv-large ugv-small)
set(GS_EMBED "")
foreach(name ${GS_VEHICLE_FILES})
  file(READ ${CMAKE_CURRENT_SOURCE_DIR}/data/${name}.yaml content)
  string(APPEND GS_EMBED "  {\"${name}\", R\"gsyaml(${content})gsyaml\"},\n")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS data/${name}.yaml)
endforeach()
configure_file(src/builtin_vehicles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_vehicles.cpp @ONLY)

add_library(groundstar_vehicles src/vehicle.cpp ${CMAKE_CURRENT_BINARY_DIR}/builtin_vehicles.cpp)
add_library(groundstar::vehicles ALIAS groundstar_vehicles)
target_include_directories(groundstar_vehicles PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
                                               PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(groundstar_vehicles PUBLIC groundstar::common PRIVATE groundstar::yaml)
groundstar_warnings(groundstar_vehicles)
groundstar_install(groundstar_vehicles vehicles)
install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
