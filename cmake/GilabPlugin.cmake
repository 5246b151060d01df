# SPDX-License-Identifier: Apache-2.0
# gilab_add_plugin(NAME source...): an integrator plugin, the module gilab_NAME.so, built
# against the SDK alone. One definition for the plugins in this tree and for plugins built
# against an installed gilab (find_package(gilab) includes this file).
#  - The poison folder comes first on the include path: including Embree, OIIO, OCIO,
#    tinyxml2 or tinyobjloader from a plugin is a compile error.
#  - -Wl,--no-undefined: a plugin cannot link against them either, and a missing symbol fails
#    the build instead of the load.
#  - Hidden visibility: a plugin exports only gilab_plugin_api_version and gilab_plugin_register.
#  - No "lib" prefix: gilab loads every gilab_*.so in its plugin folders.
# C sources get the C interface (gilab::c_api, gilab_api.h); C++ sources the whole SDK
# (gilab::sdk: the C++ helpers, C++20 and GLM).
function(gilab_add_plugin name)
  if(NOT ARGN)
    message(FATAL_ERROR "gilab_add_plugin(${name}): no sources")
  endif()
  set(target gilab_${name})
  add_library(${target} MODULE ${ARGN})
  set(cxx FALSE)
  foreach(src IN LISTS ARGN)
    if(src MATCHES "\\.(cpp|cc|cxx|C)$")
      set(cxx TRUE)
    endif()
  endforeach()
  if(cxx)
    target_link_libraries(${target} PRIVATE gilab::sdk)
  else()
    target_link_libraries(${target} PRIVATE gilab::c_api)
  endif()
  target_include_directories(${target} BEFORE PRIVATE ${GILAB_POISON_DIR})
  # (clang links the sanitizer runtimes into executables only: a sanitized plugin leaves them
  # undefined for the host to provide)
  if(NOT GILAB_SANITIZE AND NOT GILAB_FUZZ)
    target_link_options(${target} PRIVATE -Wl,--no-undefined)
  endif()
  set_target_properties(${target} PROPERTIES
    PREFIX ""
    C_VISIBILITY_PRESET hidden
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
  if(GILAB_PLUGIN_OUTPUT_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${GILAB_PLUGIN_OUTPUT_DIR})
  endif()
  install(TARGETS ${target} LIBRARY DESTINATION lib/gilab)
  set_property(GLOBAL APPEND PROPERTY GILAB_PLUGIN_TARGETS ${target})
endfunction()
