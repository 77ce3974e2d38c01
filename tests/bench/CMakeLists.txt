# Google Benchmark programs (release build; `make bench` writes their JSON to build/release/bench/).
find_package(benchmark REQUIRED CONFIG)
function(irbl_add_bench name)
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE benchmark::benchmark benchmark::benchmark_main ${B_LIBS})
  irbl_warnings(${name})
endfunction()

irbl_add_bench(bench_support SOURCES support_bench.cpp LIBS irbl_core Threads::Threads)
foreach(module geometry cell map control pipeline sim)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${module}/CMakeLists.txt)
    add_subdirectory(${module})
  endif()
endforeach()
add_subdirectory(livox)  # Livox MID-360 parser bench
