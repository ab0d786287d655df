# Installing groundstar as a package: `cmake --install build --prefix P` puts the libraries,
# their public headers, the CLI and a CMake package there, so another project can
#   find_package(groundstar) and link groundstar::planner, groundstar::sim, ...
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# groundstar_install(<target> <name>): exported as groundstar::<name>.
function(groundstar_install target name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name})
  install(TARGETS ${target} EXPORT groundstarTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# After every library is declared: the export set and the package's config files.
function(groundstar_install_package)
  set(dir ${CMAKE_INSTALL_LIBDIR}/cmake/groundstar)
  install(EXPORT groundstarTargets NAMESPACE groundstar:: DESTINATION ${dir})
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/groundstarConfig.cmake.in
                                ${PROJECT_BINARY_DIR}/groundstarConfig.cmake
                                INSTALL_DESTINATION ${dir})
  write_basic_package_version_file(${PROJECT_BINARY_DIR}/groundstarConfigVersion.cmake
                                   COMPATIBILITY SameMinorVersion)
  install(FILES ${PROJECT_BINARY_DIR}/groundstarConfig.cmake
                ${PROJECT_BINARY_DIR}/groundstarConfigVersion.cmake DESTINATION ${dir})
endfunction()
