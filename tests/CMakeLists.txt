# One GoogleTest binary for unit, statistical and render tests; a second, minimal host that
# implements the plugin interface without Embree, OIIO, OCIO or tinyxml2 (examples/foreign-host,
# also built out of tree against an installed gilab by the install test).
add_subdirectory(${PROJECT_SOURCE_DIR}/examples/foreign-host ${CMAKE_CURRENT_BINARY_DIR}/foreign_host)
add_subdirectory(bad_plugins)
add_subdirectory(fuzz)

file(GLOB GILAB_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/unit/*.cpp
     ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cpp)
# join_cluster as a build without MPI has it, for its refusal to run as one of several ranks
list(APPEND GILAB_TEST_SOURCES ${PROJECT_SOURCE_DIR}/host/src/dist/no_mpi_cluster.cpp)
add_executable(gilab_tests ${GILAB_TEST_SOURCES})
# plugin/ too: the MIS tests exercise bdpt/mis_weight.hpp on synthetic paths
target_include_directories(gilab_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/plugin)
target_link_libraries(gilab_tests PRIVATE gilab_host OpenImageIO::OpenImageIO
  OpenColorIO::OpenColorIO GTest::gtest_main)
target_compile_definitions(gilab_tests PRIVATE
  GILAB_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
  GILAB_BINARY="$<TARGET_FILE:gilab>"
  GILAB_FOREIGN_HOST="$<TARGET_FILE:gilab_foreign_host>"
  GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GILAB_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared"
  GILAB_BAD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/bad_plugins")
# A library whose constructor keeps the dynamic loader's lock for the loader-lock test.
add_library(gilab_slow_constructor MODULE loader_lock/slow_constructor.cpp)
set_target_properties(gilab_slow_constructor PROPERTIES PREFIX ""
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/test_libraries)
target_compile_definitions(gilab_tests PRIVATE
  GILAB_SLOW_CONSTRUCTOR="$<TARGET_FILE:gilab_slow_constructor>")
add_dependencies(gilab_tests gilab_slow_constructor)
add_dependencies(gilab_tests gilab gilab_path gilab_volpath gilab_bdpt gilab_ir gilab_rsm gilab_iir gilab_foreign_host gilab_wrong_version gilab_no_entry gilab_throws gilab_nan_at_pixel gilab_frame_counter gilab_interface_11)

include(GoogleTest)
gtest_discover_tests(gilab_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# The plugin boundary, checked on the built binaries: plugins need no host library.
add_test(NAME plugin_links_only_the_sdk
         COMMAND ${CMAKE_COMMAND} -DPLUGIN=$<TARGET_FILE:gilab_path>
                 -DFOREIGN=$<TARGET_FILE:gilab_foreign_host>
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_boundary.cmake)

# The host's layers: every include of host/src runs downward; the check refuses an upward one.
add_test(NAME include_layers
         COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR}/host/src
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
add_test(NAME include_layers_refuses_an_upward_include
         COMMAND ${CMAKE_COMMAND} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/data/layers_upward
                 -P ${CMAKE_CURRENT_SOURCE_DIR}/check_layers.cmake)
set_tests_properties(include_layers_refuses_an_upward_include PROPERTIES
                     PASS_REGULAR_EXPRESSION "upward.hpp \\(layer 4\\) includes \"render/film.hpp\" \\(layer 5\\)")

# `gilab compare` end to end: one run writes a report folder (fixture), a second must take the
# reference from the cache (its options in a TOML file); gilab_compare_tests reads both folders.
set(GILAB_COMPARE_DIR ${CMAKE_CURRENT_BINARY_DIR}/compare)
add_test(NAME compare_report_run
         COMMAND ${CMAKE_COMMAND} -E env XDG_CACHE_HOME=${GILAB_COMPARE_DIR}/cache
                 $<TARGET_FILE:gilab> compare ${PROJECT_SOURCE_DIR}/scenes/cornell-box.xml
                 -D res=48 --spp 16 --reference-time 6 --reference-integrator bdpt:max_depth=8
                 --integrator clamped_ir:vpl_count=8,64,512,max_depth=8
                 --integrator bdpt:max_depth=8 --integrator ir:vpl_count=-1
                 -o ${GILAB_COMPARE_DIR}/report -q)
add_test(NAME compare_report_cached_run
         COMMAND ${CMAKE_COMMAND} -E env XDG_CACHE_HOME=${GILAB_COMPARE_DIR}/cache
                 $<TARGET_FILE:gilab> --config ${CMAKE_CURRENT_SOURCE_DIR}/compare/cached-run.toml
                 compare ${PROJECT_SOURCE_DIR}/scenes/cornell-box.xml
                 -o ${GILAB_COMPARE_DIR}/report-cached -q)
add_test(NAME compare_report_clean COMMAND ${CMAKE_COMMAND} -E rm -rf ${GILAB_COMPARE_DIR})
set_tests_properties(compare_report_clean PROPERTIES FIXTURES_SETUP compare_clean)
set_tests_properties(compare_report_run PROPERTIES FIXTURES_SETUP compare_report
                     FIXTURES_REQUIRED compare_clean)
set_tests_properties(compare_report_cached_run PROPERTIES FIXTURES_SETUP compare_report
                     FIXTURES_REQUIRED compare_clean DEPENDS compare_report_run)
add_executable(gilab_compare_tests compare/test_report.cpp)
target_link_libraries(gilab_compare_tests PRIVATE gilab_host GTest::gtest_main)
target_compile_definitions(gilab_compare_tests PRIVATE
  GILAB_COMPARE_REPORT="${GILAB_COMPARE_DIR}/report"
  GILAB_COMPARE_REPORT_CACHED="${GILAB_COMPARE_DIR}/report-cached")
gtest_discover_tests(gilab_compare_tests DISCOVERY_TIMEOUT 60
                     PROPERTIES FIXTURES_REQUIRED compare_report TIMEOUT 120)

# gilab under mpirun (Open MPI): renders, animations and comparisons against one process, and
# the faults. Where gilab is built without MPI, tests/unit/test_cluster.cpp checks its refusal.
if(GILAB_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  add_executable(gilab_mpi_tests mpi/test_mpi.cpp)
  target_link_libraries(gilab_mpi_tests PRIVATE gilab_host GTest::gtest_main)
  target_compile_definitions(gilab_mpi_tests PRIVATE GILAB_BINARY="$<TARGET_FILE:gilab>"
    GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GILAB_BAD_PLUGIN_DIR="${CMAKE_BINARY_DIR}/bad_plugins"
    MPIEXEC="${MPIEXEC_EXECUTABLE}")
  add_dependencies(gilab_mpi_tests gilab ${GILAB_PLUGIN_TARGETS} gilab_throws)
  gtest_discover_tests(gilab_mpi_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
endif()

# The parallel film, splats and map building; built alone under ThreadSanitizer by
# tools/check-robustness.sh, and run here too for its thread-count checks.
add_executable(gilab_parallel_tests tsan/test_parallel.cpp)
target_include_directories(gilab_parallel_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(gilab_parallel_tests PRIVATE gilab_host GTest::gtest_main)
target_compile_definitions(gilab_parallel_tests PRIVATE GILAB_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
  GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GILAB_SHARED_DIR="${PROJECT_SOURCE_DIR}/../shared")
add_dependencies(gilab_parallel_tests gilab_path gilab_bdpt gilab_ir gilab_rsm)
gtest_discover_tests(gilab_parallel_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)

# Incremental instant radiosity's coverage steps (CGAL's Delaunay triangulation).
add_executable(gilab_iir_tests iir/test_coverage.cpp)
target_include_directories(gilab_iir_tests PRIVATE ${PROJECT_SOURCE_DIR}/plugin)
target_link_libraries(gilab_iir_tests PRIVATE CGAL::CGAL gilab_sdk GTest::gtest_main)
gtest_discover_tests(gilab_iir_tests DISCOVERY_TIMEOUT 60)

# The installed SDK: install, build examples/ out of tree against the prefix, render with them.
# Not in sanitizer builds: their plugins need the sanitizer runtime of an instrumented
# executable, which the examples, built as users build them, are not.
if(NOT GILAB_SANITIZE AND NOT GILAB_FUZZ)
  add_test(NAME sdk_install_and_out_of_tree_plugins
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/sdk/check-install.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(sdk_install_and_out_of_tree_plugins PROPERTIES TIMEOUT 300)
endif()

# The peer box in Mitsuba 3's format is the peer benchmark's box, to the bit (tests/peer).
add_test(NAME peer_box_in_mitsuba3_format
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/peer/same-box.sh $<TARGET_FILE:gilab>
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(peer_box_in_mitsuba3_format PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 120)

# The plugin interface's ABI against the committed baseline (libabigail): breaks fail, members
# appended to the growable tables pass; both shown on edited copies of the header.
add_test(NAME plugin_abi_matches_baseline
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/abi/check-abi.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(plugin_abi_matches_baseline PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)

# The Python module (pytest), where it is built and pytest is installed.
if(TARGET gilab_python)
  execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pytest" RESULT_VARIABLE no_pytest
                  OUTPUT_QUIET ERROR_QUIET)
  if(no_pytest)
    message(STATUS "gilab: Python tests not registered (needs python3-pytest)")
  else()
    add_test(NAME python_module
             COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                     ${CMAKE_CURRENT_SOURCE_DIR}/python)
    set_tests_properties(python_module PROPERTIES TIMEOUT 300 ENVIRONMENT
      "PYTHONPATH=${CMAKE_BINARY_DIR}/python;GILAB_BINARY=$<TARGET_FILE:gilab>;GILAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  endif()
endif()

# The Blender add-on inside Debian's Blender, headless (tests/blender); skipped where Blender
# is not installed (README command 2's set-up installs it).
if(TARGET gilab_python)
  find_program(GILAB_BLENDER blender)
  if(GILAB_BLENDER)
    add_test(NAME blender_addon
             COMMAND ${GILAB_BLENDER} -b --factory-startup --python-exit-code 1
                     --python ${CMAKE_CURRENT_SOURCE_DIR}/blender/run.py)
    set_tests_properties(blender_addon PROPERTIES TIMEOUT 600 ENVIRONMENT
      "BLENDER_USER_SCRIPTS=${CMAKE_BINARY_DIR}/blender-scripts;GILAB_PYTHONPATH=${CMAKE_BINARY_DIR}/python;GILAB_BINARY=$<TARGET_FILE:gilab>;GILAB_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
  else()
    add_test(NAME blender_addon COMMAND sh -c "echo 'blender is not installed: skipped'; exit 77")
  endif()
  set_tests_properties(blender_addon PROPERTIES SKIP_RETURN_CODE 77)
  add_test(NAME blender_addon_zip
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/blender/check-zip.sh ${CMAKE_BINARY_DIR}
                   ${PROJECT_SOURCE_DIR})
  set_tests_properties(blender_addon_zip PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
endif()

# gilab against Mitsuba 0.6, side by side on 0.6 scenes of this project's (tests/mitsuba06),
# where Mitsuba 0.6 has been built by hand at $MITSUBA_DIST; skipped otherwise.
if(TARGET gilab_python)
  add_test(NAME mitsuba06_side_by_side
           COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mitsuba06/compare.py
                   $<TARGET_FILE:gilab>)
  set_tests_properties(mitsuba06_side_by_side PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
endif()
