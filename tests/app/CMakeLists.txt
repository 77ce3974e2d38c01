if(TARGET irbl_flight_config)
  irbl_add_test(test_app_flight_config SOURCES flight_config_test.cpp LIBS irbl_flight_config LABEL unit)
endif()
irbl_add_test(test_app_pipeline_parameters SOURCES pipeline_parameters_test.cpp LIBS irbl_app_common LABEL unit)
