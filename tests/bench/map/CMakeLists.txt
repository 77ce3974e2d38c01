# Map benchmarks. OctoMap (Debian liboctomap-dev) is the comparison baseline; without it
# BM_OctomapInsert is left out and BM_LocalMapInsert reports no ratio.
find_package(octomap QUIET)
irbl_add_bench(bench_map SOURCES map_bench.cpp LIBS irbl_core_map irbl_core_support)
if(octomap_FOUND)
  target_include_directories(bench_map SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
  target_link_libraries(bench_map PRIVATE ${OCTOMAP_LIBRARIES})
  target_compile_definitions(bench_map PRIVATE IRBL_BENCH_WITH_OCTOMAP)
endif()
