if(TARGET irbl_flight_config)
  irbl_add_test(test_app_flight_config SOURCES flight_config_test.cpp LIBS irbl_flight_config LABEL unit)
endif()
