# A second host, built like a plugin: SDK headers only (the poison folder makes including
# Embree, OIIO, OCIO or tinyxml2 an error), so it proves the interface is all a plugin needs.
add_executable(gilab_foreign_host main.cpp)
target_link_libraries(gilab_foreign_host PRIVATE gilab_sdk ${CMAKE_DL_LIBS})
target_include_directories(gilab_foreign_host BEFORE PRIVATE ${PROJECT_SOURCE_DIR}/plugin/sdk/poison)
