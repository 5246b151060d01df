# Benchmarks print figures and ratios against baselines measured in the same run.
foreach(b bench bench_integrators)
  if(b STREQUAL "bench")
    add_executable(gilab_bench bench_queries.cpp)
  else()
    add_executable(gilab_${b} ${b}.cpp)
  endif()
endforeach()
foreach(t gilab_bench gilab_bench_integrators)
  target_link_libraries(${t} PRIVATE gilab_host)
  target_compile_definitions(${t} PRIVATE GILAB_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
    GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_dependencies(${t} gilab_path gilab_bdpt)
endforeach()
