# The examples, built against an installed inkmat (not the source tree):
#   cmake -S examples/cpp -B build-examples -DCMAKE_PREFIX_PATH=PREFIX && cmake --build build-examples
cmake_minimum_required(VERSION 3.20)
project(inkmat_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)

find_package(inkmat 0.1 REQUIRED)

add_executable(draw_scene_string draw_scene_string.cpp)
target_link_libraries(draw_scene_string PRIVATE inkmat::inkmat)

add_executable(mesh_gbuffer mesh_gbuffer.cpp)
target_link_libraries(mesh_gbuffer PRIVATE inkmat::inkmat)
