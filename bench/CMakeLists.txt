# Benchmarks (Google Benchmark): each bench/<name>_bench.cpp is one executable bin/<name>_bench.
# Speeds are reported as ratios against a baseline measured in the same run.
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
foreach(src ${BENCH_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE mdnpg::core mdnpg::tabular benchmark::benchmark mdnpg_warnings)
endforeach()
