# The SDK: the C ABI header plus header-only C++ helpers. Plugins see nothing else.
add_library(gilab_c_api INTERFACE)
target_include_directories(gilab_c_api INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/sdk/include> $<INSTALL_INTERFACE:include>)
set_target_properties(gilab_c_api PROPERTIES EXPORT_NAME c_api)
add_library(gilab_sdk INTERFACE)
target_link_libraries(gilab_sdk INTERFACE gilab_c_api glm::glm)
target_compile_features(gilab_sdk INTERFACE cxx_std_20)
set_target_properties(gilab_sdk PROPERTIES EXPORT_NAME sdk)
add_library(gilab::c_api ALIAS gilab_c_api)
add_library(gilab::sdk ALIAS gilab_sdk)

set(GILAB_PLUGIN_OUTPUT_DIR ${CMAKE_BINARY_DIR}/plugins)
include(GilabPlugin)

add_subdirectory(path)
add_subdirectory(bdpt)
add_subdirectory(ir)
add_subdirectory(rsm)
add_subdirectory(iir)
add_subdirectory(direct)
add_subdirectory(ptracer)
add_subdirectory(volpath)

# The installed SDK: headers, the poison folder, a CMake package (find_package(gilab CONFIG))
# and a pkg-config file for builds without CMake.
include(CMakePackageConfigHelpers)
set(GILAB_INSTALL_POISON_DIR share/gilab/poison)
set(GILAB_INSTALL_PLUGIN_DIR lib/gilab)
set(GILAB_INSTALL_CMAKE_DIR lib/cmake/gilab)
file(STRINGS sdk/include/gilab/gilab_api.h api_line REGEX "^#define GILAB_API_VERSION ")
string(REGEX MATCH "[0-9]+" GILAB_API_VERSION "${api_line}")
install(DIRECTORY sdk/include/gilab DESTINATION include)
install(DIRECTORY sdk/poison/ DESTINATION ${GILAB_INSTALL_POISON_DIR})
install(TARGETS gilab_c_api gilab_sdk EXPORT gilabTargets)
install(EXPORT gilabTargets NAMESPACE gilab:: DESTINATION ${GILAB_INSTALL_CMAKE_DIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/package/gilabConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/gilabConfig.cmake INSTALL_DESTINATION ${GILAB_INSTALL_CMAKE_DIR}
  PATH_VARS GILAB_INSTALL_POISON_DIR GILAB_INSTALL_PLUGIN_DIR)
# The package version is the project's; the interface version is GILAB_API_VERSION.
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/gilabConfigVersion.cmake
  VERSION ${PROJECT_VERSION} COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gilabConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/gilabConfigVersion.cmake ${PROJECT_SOURCE_DIR}/cmake/GilabPlugin.cmake
  DESTINATION ${GILAB_INSTALL_CMAKE_DIR})
configure_file(${PROJECT_SOURCE_DIR}/cmake/package/gilab-sdk.pc.in
  ${CMAKE_CURRENT_BINARY_DIR}/gilab-sdk.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/gilab-sdk.pc DESTINATION lib/pkgconfig)
