# The SDK: C ABI header plus header-only C++ helpers. Plugins see nothing else.
add_library(gilab_sdk INTERFACE)
target_include_directories(gilab_sdk INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/sdk/include)
target_link_libraries(gilab_sdk INTERFACE glm::glm)

# gilab_add_plugin(NAME sources...): a loadable module linked against the SDK alone. The poison
# folder comes first on its include path, so including Embree, OIIO, OCIO or tinyxml2 from a
# plugin is a compile error, and --no-undefined makes a link against them impossible too.
function(gilab_add_plugin name)
  add_library(gilab_${name} MODULE ${ARGN})
  target_link_libraries(gilab_${name} PRIVATE gilab_sdk)
  target_include_directories(gilab_${name} BEFORE PRIVATE ${PROJECT_SOURCE_DIR}/plugin/sdk/poison)
  # (clang links the sanitizer runtimes into executables only: a sanitized plugin leaves them
  # undefined for the host to provide)
  if(NOT GILAB_SANITIZE AND NOT GILAB_FUZZ)
    target_link_options(gilab_${name} PRIVATE -Wl,--no-undefined)
  endif()
  set_target_properties(gilab_${name} PROPERTIES
    PREFIX ""
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/plugins)
  install(TARGETS gilab_${name} LIBRARY DESTINATION lib/gilab)
endfunction()

add_subdirectory(path)
add_subdirectory(bdpt)
add_subdirectory(ir)
add_subdirectory(rsm)
add_subdirectory(iir)
add_subdirectory(direct)
add_subdirectory(ptracer)

install(DIRECTORY sdk/include/gilab DESTINATION include)
