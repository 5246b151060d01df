# SPDX-License-Identifier: Apache-2.0
# An integrator plugin in C11, against an installed gilab's C interface (gilab_api.h) alone:
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=/where/gilab/is/installed && cmake --build build
cmake_minimum_required(VERSION 3.20)
project(gilab_ao_c LANGUAGES C)
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
find_package(gilab 0.1 CONFIG REQUIRED)
gilab_add_plugin(ao_c ao.c)
target_link_libraries(gilab_ao_c PRIVATE m)
