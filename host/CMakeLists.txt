file(GLOB_RECURSE GILAB_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM GILAB_HOST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/main.cpp)

# Everything but the CLI, so that tests and benchmarks use the very same host.
add_library(gilab_host STATIC ${GILAB_HOST_SOURCES})
target_include_directories(gilab_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gilab_host PUBLIC gilab_sdk embree OpenImageIO::OpenImageIO
  OpenColorIO::OpenColorIO tinyxml2::tinyxml2 TBB::tbb tinyobjloader::tinyobjloader
  nlohmann_json::nlohmann_json ZLIB::ZLIB ${CMAKE_DL_LIBS})
target_compile_definitions(gilab_host PUBLIC GILAB_VERSION="${PROJECT_VERSION}"
  GILAB_SOURCE_OCIO_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/ocio/config.ocio")

add_executable(gilab src/cli/main.cpp)
target_link_libraries(gilab PRIVATE gilab_host CLI11::CLI11)
set_target_properties(gilab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The OCIO config travels with the binary: build tree and install tree alike.
configure_file(ocio/config.ocio ${CMAKE_BINARY_DIR}/ocio/config.ocio COPYONLY)
install(TARGETS gilab RUNTIME DESTINATION bin)
install(FILES ocio/config.ocio DESTINATION share/gilab/ocio)
