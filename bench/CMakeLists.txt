# Benchmarks print figures and ratios against baselines measured in the same run.
add_executable(gilab_bench bench_queries.cpp)
target_link_libraries(gilab_bench PRIVATE gilab_host)
target_compile_definitions(gilab_bench PRIVATE GILAB_PLUGIN_DIR="${CMAKE_BINARY_DIR}/plugins"
  GILAB_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(gilab_bench gilab_path)
