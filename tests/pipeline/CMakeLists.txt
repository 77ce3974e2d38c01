# The pipeline module's objects need every core module they call.
set(IRBL_PIPELINE_DEPS irbl_core_pipeline irbl_core_cell irbl_core_geometry irbl_core_map irbl_core_control
                       irbl_core_estimation irbl_core_support)
irbl_add_test(test_pipeline_failsafe SOURCES failsafe_monitor_test.cpp LIBS ${IRBL_PIPELINE_DEPS} LABEL core)
irbl_add_test(test_pipeline_robot SOURCES robot_pipeline_test.cpp LIBS ${IRBL_PIPELINE_DEPS} LABEL unit)
irbl_add_test(test_pipeline_config SOURCES pipeline_config_test.cpp LIBS ${IRBL_PIPELINE_DEPS} LABEL core)
# Safe-overflow property through the real pipeline: B against the whole world, up to 100 robots
# and 20,000 voxels (40 cases: each builds a pipeline and brute-forces every sample).
irbl_add_test(test_pipeline_safety_overflow PROPERTY SOURCES safety_overflow_property_test.cpp
              LIBS ${IRBL_PIPELINE_DEPS} LABEL property ENV "RC_PARAMS=max_success=40")
