# The Blender add-on: installed beside the Python module it drives (lib/gilab/blender), and as
# a zip for Blender's add-on installer (share/gilab/gilab_blender.zip) that records where the
# module was installed. The build tree links it where the tests' Blender looks for add-ons.
set(GILAB_ADDON_SOURCES __init__.py compare.py engine.py export.py importer.py locate.py
                        materials.py properties.py translate.py)
list(TRANSFORM GILAB_ADDON_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/gilab_blender/)
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/blender-scripts/addons)
file(CREATE_LINK ${CMAKE_CURRENT_SOURCE_DIR}/gilab_blender
     ${CMAKE_BINARY_DIR}/blender-scripts/addons/gilab_blender SYMBOLIC)

install(FILES ${GILAB_ADDON_SOURCES} DESTINATION lib/gilab/blender/gilab_blender)
install(CODE "
  set(prefix \"\$ENV{DESTDIR}\${CMAKE_INSTALL_PREFIX}\")
  set(stage \"${CMAKE_BINARY_DIR}/blender-zip/gilab_blender\")
  file(REMOVE_RECURSE \"${CMAKE_BINARY_DIR}/blender-zip\")
  file(COPY ${GILAB_ADDON_SOURCES} DESTINATION \"\${stage}\")
  file(WRITE \"\${stage}/install_location.py\"
       \"# Written by cmake --install: where gilab's Python module was installed.\\nPYTHON_DIR = r'\${CMAKE_INSTALL_PREFIX}/lib/gilab/python'\\n\")
  file(MAKE_DIRECTORY \"\${prefix}/share/gilab\")
  execute_process(COMMAND \${CMAKE_COMMAND} -E tar cf \"\${prefix}/share/gilab/gilab_blender.zip\"
                          --format=zip gilab_blender
                  WORKING_DIRECTORY \"${CMAKE_BINARY_DIR}/blender-zip\" RESULT_VARIABLE failed)
  if(failed)
    message(FATAL_ERROR \"could not write gilab_blender.zip\")
  endif()
  message(STATUS \"Installing: \${prefix}/share/gilab/gilab_blender.zip (Blender add-on)\")
")
