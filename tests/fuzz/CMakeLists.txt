# Fuzzing the scene loader, the mesh readers and the .vol grid reader. Each target's seed inputs and the crash inputs
# kept after fixing them (regressions/<target>/) are replayed by every build as a CTest test
# (gilab_replay_<target>); with -DGILAB_FUZZ=ON and clang, gilab_fuzz_<target> are the
# libFuzzer binaries that tools/check-robustness.sh runs for a bounded time.
set(GILAB_FUZZ_SEEDS_xml ${PROJECT_SOURCE_DIR}/scenes/*.xml ${PROJECT_SOURCE_DIR}/tests/bad/*.xml)
set(GILAB_FUZZ_SEEDS_obj ${PROJECT_SOURCE_DIR}/tests/bad/data/*.obj)
set(GILAB_FUZZ_SEEDS_ply ${PROJECT_SOURCE_DIR}/scenes/meshes/*.ply ${PROJECT_SOURCE_DIR}/tests/bad/data/*.ply)
set(GILAB_FUZZ_SEEDS_serialized ${PROJECT_SOURCE_DIR}/tests/bad/data/*.serialized)
set(GILAB_FUZZ_SEEDS_vol ${PROJECT_SOURCE_DIR}/tests/bad/data/*.vol ${PROJECT_SOURCE_DIR}/tests/data/*.vol)

foreach(target xml obj ply serialized vol)
  file(GLOB inputs CONFIGURE_DEPENDS ${GILAB_FUZZ_SEEDS_${target}}
       ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target}/*)
  add_executable(gilab_replay_${target} fuzz_${target}.cpp replay_main.cpp)
  target_link_libraries(gilab_replay_${target} PRIVATE gilab_host)
  target_compile_definitions(gilab_replay_${target} PRIVATE GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME fuzz_replay_${target} COMMAND gilab_replay_${target} ${inputs})
  if(GILAB_FUZZ)
    add_executable(gilab_fuzz_${target} fuzz_${target}.cpp)
    target_link_libraries(gilab_fuzz_${target} PRIVATE gilab_host)
    target_compile_definitions(gilab_fuzz_${target} PRIVATE GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
    target_link_options(gilab_fuzz_${target} PRIVATE -fsanitize=fuzzer)
    # the seed corpus, listed for the fuzz script
    string(REPLACE ";" "\n" lines "${inputs}")
    file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/seeds_${target}.txt "${lines}\n")
  endif()
endforeach()
