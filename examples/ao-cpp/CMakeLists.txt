# SPDX-License-Identifier: Apache-2.0
# An integrator plugin built out of tree, against an installed gilab only:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/gilab/is/installed && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(gilab_ao_cpp LANGUAGES CXX)
find_package(gilab 0.1 CONFIG REQUIRED)
gilab_add_plugin(ao_cpp ao.cpp)
