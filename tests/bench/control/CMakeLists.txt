if(TARGET irbl_reference_control)
  irbl_add_bench(bench_control SOURCES control_bench.cpp
    LIBS irbl_core_control irbl_core_estimation irbl_reference_control)
endif()
