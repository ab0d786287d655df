# The Python module `groundstar` (pybind11): build/python/groundstar.<abi>.so, importable with
# PYTHONPATH=build/python; `cmake --install` puts it in Python's site-packages under the prefix.
set(PYBIND11_FINDPYTHON ON)
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter, whose NumPy and pytest the packages give (not a pyenv on PATH).
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python COMPONENTS Interpreter Development.Module REQUIRED)
find_package(pybind11 CONFIG REQUIRED)
# For the tests (tests/CMakeLists.txt), which run pytest with this interpreter.
set(GROUNDSTAR_PYTHON_EXECUTABLE ${Python_EXECUTABLE} CACHE INTERNAL "")

# A shared module links the static libraries: they are compiled position independent.
foreach(lib groundstar_files groundstar_yaml groundstar_runtime groundstar_worlds
            groundstar_vehicles groundstar_planner groundstar_sim groundstar_render
            groundstar_experiment)
  set_target_properties(${lib} PROPERTIES POSITION_INDEPENDENT_CODE ON)
endforeach()

pybind11_add_module(groundstar_python groundstar_module.cpp)
set_target_properties(groundstar_python PROPERTIES OUTPUT_NAME groundstar
                      LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/python)
target_link_libraries(groundstar_python PRIVATE groundstar::experiment groundstar::worlds
                                                groundstar::vehicles groundstar::planner
                                                groundstar::sim groundstar::render)
groundstar_warnings(groundstar_python)
install(TARGETS groundstar_python
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
configure_file(groundstar.pyi ${PROJECT_BINARY_DIR}/python/groundstar.pyi COPYONLY)
install(FILES groundstar.pyi DESTINATION ${CMAKE_INSTALL_LIBDIR}/python3/dist-packages)
