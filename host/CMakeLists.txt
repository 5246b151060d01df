file(GLOB_RECURSE GILAB_HOST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
list(REMOVE_ITEM GILAB_HOST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/src/cli/main.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/io/image_io_module.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/dist/mpi_cluster.cpp
  ${CMAKE_CURRENT_SOURCE_DIR}/src/dist/no_mpi_cluster.cpp)

# The image I/O module: the only code that links OpenImageIO and OpenColorIO, loaded by the
# host on a helper thread (io/image_io.cpp) so that OIIO's 0.3 s of library loading overlaps
# the scene's parsing and rendering instead of preceding main().
add_library(gilab_image_io MODULE src/io/image_io_module.cpp)
target_include_directories(gilab_image_io PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gilab_image_io PRIVATE gilab_sdk OpenImageIO::OpenImageIO
  OpenColorIO::OpenColorIO)
target_compile_definitions(gilab_image_io PRIVATE
  GILAB_SOURCE_OCIO_CONFIG="${CMAKE_CURRENT_SOURCE_DIR}/ocio/config.ocio")
set_target_properties(gilab_image_io PROPERTIES OUTPUT_NAME gilab-image-io
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR} CXX_VISIBILITY_PRESET hidden
  VISIBILITY_INLINES_HIDDEN ON)
if(NOT GILAB_SANITIZE AND NOT GILAB_FUZZ) # sanitizer runtimes come from the executable
  target_link_options(gilab_image_io PRIVATE -Wl,--no-undefined)
endif()
# The module's libraries, dependencies before their users, for the loader to open one by one
# (io/image_io.cpp says why).
add_custom_command(TARGET gilab_image_io POST_BUILD
  COMMAND sh ${CMAKE_SOURCE_DIR}/tools/load-order.sh $<TARGET_FILE:gilab_image_io>
  VERBATIM)

# Everything but the CLI, so that tests and benchmarks use the very same host.
add_library(gilab_host STATIC ${GILAB_HOST_SOURCES})
target_include_directories(gilab_host PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/src)
target_link_libraries(gilab_host PUBLIC gilab_sdk embree tinyxml2::tinyxml2 TBB::tbb tinyobjloader::tinyobjloader
  nlohmann_json::nlohmann_json ZLIB::ZLIB ${CMAKE_DL_LIBS})
target_compile_definitions(gilab_host PUBLIC GILAB_VERSION="${PROJECT_VERSION}"
  PRIVATE GILAB_IMAGE_IO_MODULE_PATH="$<TARGET_FILE:gilab_image_io>")
add_dependencies(gilab_host gilab_image_io)

# MPI (Open MPI from Debian) is linked into the executable alone: the host library reaches it
# through dist/cluster.hpp, so tests, benchmarks and the Python module run without it.
set(MPI_CXX_SKIP_MPICXX ON) # the C interface is all gilab uses
option(GILAB_MPI "Run under mpirun when MPI is installed (libopenmpi-dev)" ON)
if(GILAB_MPI)
  find_package(MPI COMPONENTS CXX)
endif()
if(MPI_CXX_FOUND)
  add_executable(gilab src/cli/main.cpp src/dist/mpi_cluster.cpp)
  target_link_libraries(gilab PRIVATE gilab_host CLI11::CLI11 MPI::MPI_CXX)
  set(GILAB_HAVE_MPI ON PARENT_SCOPE)
else()
  message(STATUS "gilab: built without MPI (install libopenmpi-dev to run under mpirun)")
  add_executable(gilab src/cli/main.cpp src/dist/no_mpi_cluster.cpp)
  target_link_libraries(gilab PRIVATE gilab_host CLI11::CLI11)
  set(GILAB_HAVE_MPI OFF PARENT_SCOPE)
endif()
set_target_properties(gilab PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# The OCIO config travels with the binary: build tree and install tree alike.
configure_file(ocio/config.ocio ${CMAKE_BINARY_DIR}/ocio/config.ocio COPYONLY)
install(TARGETS gilab RUNTIME DESTINATION bin)
install(TARGETS gilab_image_io LIBRARY DESTINATION lib/gilab)
install(FILES $<TARGET_FILE:gilab_image_io>.load-order DESTINATION lib/gilab)
install(FILES ocio/config.ocio DESTINATION share/gilab/ocio)
# The lanes kernels: sqrt without errno, so that their loops vectorize.
set_source_files_properties(src/render/lane_kernels.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
