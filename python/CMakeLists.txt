# The Python module `gilab` (pybind11), on the host library the executable uses.
pybind11_add_module(gilab_python MODULE gilab_module.cpp scene_dict.cpp)
target_link_libraries(gilab_python PRIVATE gilab_host)
target_include_directories(gilab_python PRIVATE ${CMAKE_SOURCE_DIR}/host/src)
set_target_properties(gilab_python PROPERTIES OUTPUT_NAME gilab
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)
get_property(GILAB_PLUGIN_TARGETS GLOBAL PROPERTY GILAB_PLUGIN_TARGETS)
add_dependencies(gilab_python gilab_image_io ${GILAB_PLUGIN_TARGETS})
install(TARGETS gilab_python LIBRARY DESTINATION lib/gilab/python)
