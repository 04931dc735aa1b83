# A zoo model plugin built out of tree, against an installed zoo:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<zoo prefix> && cmake --build build
#   ZOO_PLUGIN_PATH=$PWD/build zoo plugins
cmake_minimum_required(VERSION 3.18)
project(zoo_plugin_template LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(zoo 0.1 REQUIRED)

zoo_add_plugin(template
  SOURCES
    src/linear_motion_model.cpp
    src/plugin.cpp)
target_compile_options(template PRIVATE -Wall -Wextra)
