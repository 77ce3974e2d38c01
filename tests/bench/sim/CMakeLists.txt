irbl_add_bench(bench_sim SOURCES sim_bench.cpp LIBS irbl_hal_sim irbl_core_estimation)
