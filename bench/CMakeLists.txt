find_package(benchmark 1.7 REQUIRED)
# One benchmark program per file: bench/<name>_bench.cc -> build/bin/<name>_bench.
file(GLOB bench_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cc)
foreach(src ${bench_sources})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE vantage::io benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE VANTAGE_SHARE_DIR="${VANTAGE_SHARE_DIR}")
endforeach()
