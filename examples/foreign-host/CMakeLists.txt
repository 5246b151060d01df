# SPDX-License-Identifier: Apache-2.0
# A renderer of its own that loads gilab's integrator plugins: the worked example of embedding
# them in another program, built against the SDK alone, from an installed gilab
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/gilab/is/installed && cmake --build build
# or inside gilab's tree, where it is one of the tests. The poison folder makes including
# Embree, OIIO, OCIO or tinyxml2 an error: the interface is all a host of the plugins needs.
cmake_minimum_required(VERSION 3.20)
project(gilab_foreign_host LANGUAGES CXX)
if(NOT TARGET gilab::sdk)
  find_package(gilab 0.1 CONFIG REQUIRED)
endif()
add_executable(gilab_foreign_host main.cpp)
target_link_libraries(gilab_foreign_host PRIVATE gilab::sdk ${CMAKE_DL_LIBS})
target_include_directories(gilab_foreign_host BEFORE PRIVATE ${GILAB_POISON_DIR})
