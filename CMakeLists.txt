cmake_minimum_required(VERSION 3.20)
project(gilab VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
# -O3 and never fast-math: the estimators rely on IEEE semantics (NaN checks, infinities).
set(CMAKE_CXX_FLAGS_RELEASE "-O3 -DNDEBUG")
# Neither changes a result: math functions set no errno, and floating-point exception flags,
# which gilab never reads (non-finite values are caught by value), are not side effects the
# compiler must keep (clang's default). Branch-free loops then vectorize, sqrt inlines.
add_compile_options(-fno-math-errno -fno-trapping-math)
# -Wno-restrict: GCC 12 reports false overlaps in std::string concatenation at -O3 (GCC PR 105329).
add_compile_options(-Wall -Wextra -Wno-missing-field-initializers $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)

option(GILAB_FUZZ "Build the libFuzzer targets (clang; instruments everything for coverage)" OFF)
option(GILAB_BENCH "Build the benchmarks" ON)
option(GILAB_SANITIZE "Build with -fsanitize=<value> (e.g. address,undefined or thread)" "")
if(GILAB_SANITIZE)
  add_compile_options(-fsanitize=${GILAB_SANITIZE} -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${GILAB_SANITIZE})
  if(GILAB_SANITIZE MATCHES "thread")
    add_compile_definitions(GILAB_TSAN) # util/parallel.hpp: std::threads instead of TBB
  endif()
endif()
if(GILAB_FUZZ)
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

# Link-time optimization in optimized builds: the host's query and shading entry points then
# inline into one another (about 3 % faster renders). Plugins gain nothing from it across the
# C interface, and sanitizer and fuzzing builds keep their plain objects.
if(CMAKE_BUILD_TYPE MATCHES "Release|RelWithDebInfo" AND NOT GILAB_SANITIZE AND NOT GILAB_FUZZ)
  include(CheckIPOSupported)
  check_ipo_supported(RESULT GILAB_IPO OUTPUT GILAB_IPO_MESSAGE)
  if(GILAB_IPO)
    set(CMAKE_INTERPROCEDURAL_OPTIMIZATION ON)
    # GCC 12 reports false string overflows in std::string code inlined at link time.
    add_link_options($<$<CXX_COMPILER_ID:GNU>:-Wno-stringop-overflow$<SEMICOLON>-Wno-stringop-overread>)
  endif()
endif()

list(APPEND CMAKE_MODULE_PATH ${CMAKE_CURRENT_SOURCE_DIR}/cmake)
find_package(glm REQUIRED)
find_package(embree 3 REQUIRED)
find_package(OpenImageIO MODULE REQUIRED)
find_package(OpenColorIO MODULE REQUIRED)
find_package(tinyxml2 REQUIRED)
find_package(TBB REQUIRED)
find_package(CLI11 REQUIRED)
find_package(tinyobjloader REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CGAL REQUIRED)
find_package(ZLIB REQUIRED)
find_package(GTest REQUIRED)

# The headers that #error, first on the include path of plugins and of the foreign host.
set(GILAB_POISON_DIR ${CMAKE_CURRENT_SOURCE_DIR}/plugin/sdk/poison)
add_subdirectory(plugin)
add_subdirectory(host)
# Apache-2.0 (LICENSE), installed with the package for whoever embeds or redistributes it.
install(FILES LICENSE DESTINATION share/doc/gilab)
# What rendering needs and nothing else (README command 1): the executable, its image I/O
# module and the plugins. The tests, benchmarks and fuzzers come with the default target.
get_property(GILAB_PLUGIN_TARGETS GLOBAL PROPERTY GILAB_PLUGIN_TARGETS)
add_custom_target(renderer)
add_dependencies(renderer gilab gilab_image_io ${GILAB_PLUGIN_TARGETS})

# The Python module, where pybind11 and NumPy are installed (Debian: pybind11-dev,
# python3-dev, python3-numpy); not in sanitizer or fuzzing builds, whose runtimes a plain
# interpreter lacks. Debian's interpreter, which those packages belong to, goes before any
# other python3 on the PATH (pyenv's, say).
option(GILAB_PYTHON "Build the Python module when pybind11 and NumPy are present" ON)
if(GILAB_PYTHON AND NOT GILAB_SANITIZE AND NOT GILAB_FUZZ)
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module NumPy)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 CONFIG QUIET)
  if(Python3_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND)
    add_subdirectory(python)
    add_subdirectory(blender)
  else()
    message(STATUS "gilab: the Python module is not built (needs pybind11-dev, python3-dev and python3-numpy)")
  endif()
endif()
if(GILAB_BENCH)
  add_subdirectory(bench)
endif()

enable_testing()
add_subdirectory(tests)
