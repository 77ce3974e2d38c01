# The pipeline module's objects need every core module they call.
set(IRBL_PIPELINE_DEPS irbl_core_pipeline irbl_core_cell irbl_core_geometry irbl_core_map irbl_core_control
                       irbl_core_estimation irbl_core_support)
irbl_add_test(test_pipeline_failsafe SOURCES failsafe_monitor_test.cpp LIBS ${IRBL_PIPELINE_DEPS} LABEL core)
irbl_add_test(test_pipeline_robot SOURCES robot_pipeline_test.cpp LIBS ${IRBL_PIPELINE_DEPS} LABEL unit)
