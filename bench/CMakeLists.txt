# Benchmarks print figures and ratios against baselines measured in the same run.
add_executable(gilab_bench bench_queries.cpp)
add_executable(gilab_bench_integrators bench_integrators.cpp)
add_executable(gilab_bench_vpl bench_vpl.cpp)
add_executable(gilab_bench_lightcuts bench_lightcuts.cpp)
foreach(t gilab_bench gilab_bench_integrators gilab_bench_vpl gilab_bench_lightcuts)
  target_link_libraries(${t} PRIVATE gilab_host)
  target_compile_definitions(${t} PRIVATE GILAB_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
    GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${t} gilab_path gilab_bdpt gilab_ir gilab_rsm)
endforeach()
# What vectorized shading would save (issue 16). sqrt without errno, so that its loops vectorize.
add_executable(gilab_bench_shading bench_shading.cpp)
target_link_libraries(gilab_bench_shading PRIVATE gilab_host)
target_compile_definitions(gilab_bench_shading PRIVATE GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_source_files_properties(bench_shading.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
# A prototype of the whole-vertex wavefront, against path (issue 16).
add_executable(gilab_bench_wavefront bench_wavefront.cpp)
target_link_libraries(gilab_bench_wavefront PRIVATE gilab_host)
target_compile_definitions(gilab_bench_wavefront PRIVATE GILAB_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
  GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(gilab_bench_wavefront gilab_path)
set_source_files_properties(bench_wavefront.cpp PROPERTIES COMPILE_OPTIONS "-fno-math-errno")
