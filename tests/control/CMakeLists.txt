irbl_add_test(test_control_mpc SOURCES mpc_tracker_test.cpp LIBS irbl_core_control LABEL core)
irbl_add_test(test_control_mpc_alloc SOURCES mpc_alloc_test.cpp LIBS irbl_core_control LABEL unit)
if(TARGET irbl_reference_control)
  irbl_add_test(test_control_mpc_vs_nlopt SOURCES mpc_vs_nlopt_test.cpp
    LIBS irbl_core_control irbl_reference_control LABEL unit)
endif()
irbl_add_test(test_control_mixer SOURCES mixer_test.cpp LIBS irbl_core_control LABEL core)
irbl_add_test(test_control_closed_loop SOURCES closed_loop_test.cpp LIBS irbl_core_control LABEL core)
irbl_add_test(test_control_figure_eight SOURCES figure_eight_test.cpp LIBS irbl_core_control irbl_core_estimation LABEL unit)
