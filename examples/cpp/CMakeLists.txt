# The C++ examples. Built with the project (the tests run them), or on their own against an
# installed groundstar:
#   cmake -S examples/cpp -B build-examples -DCMAKE_PREFIX_PATH=/where/groundstar/is/installed
cmake_minimum_required(VERSION 3.25)
project(groundstar_examples LANGUAGES CXX)
if(NOT TARGET groundstar::planner)
  find_package(groundstar 0.1 REQUIRED)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

add_executable(plan_and_drive plan_and_drive.cpp)
target_link_libraries(plan_and_drive PRIVATE groundstar::worlds groundstar::vehicles
                                             groundstar::planner groundstar::sim)
add_executable(custom_world custom_world.cpp)
target_link_libraries(custom_world PRIVATE groundstar::worlds groundstar::vehicles
                                           groundstar::planner groundstar::sim)
