# Test plugins, each in its own folder: broken ones for the loader's refusal tests, and ones that
# make a protocol observable (nan_at_pixel, frame_counter).
foreach(bad wrong_version no_entry throws nan_at_pixel frame_counter interface_11)
  add_library(gilab_${bad} MODULE ${bad}.cpp)
  target_link_libraries(gilab_${bad} PRIVATE gilab_sdk)
  set_target_properties(gilab_${bad} PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
    LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bad_plugins/${bad})
endforeach()
