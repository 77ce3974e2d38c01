irbl_add_bench(bench_cell SOURCES cell_bench.cpp LIBS irbl_core_cell irbl_core_geometry irbl_core_support)
target_include_directories(bench_cell PRIVATE ${PROJECT_SOURCE_DIR}/tests/cell)
