irbl_add_bench(bench_livox SOURCES livox_bench.cpp LIBS irbl_hal_livox)
