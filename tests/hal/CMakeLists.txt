irbl_add_test(test_hal_rt_executive SOURCES rt_executive_test.cpp LIBS irbl_hal_linux LABEL unit TIMING_SUITES)
if(TARGET irbl_flight_log)
  irbl_add_test(test_hal_flight_log
    SOURCES file_log_writer_test.cpp file_log_writer_crash_test.cpp file_log_writer_full_disk_test.cpp
            flight_log_reader_test.cpp
    LIBS irbl_hal_linux irbl_flight_log LABEL unit)
endif()
irbl_add_test(test_hal_lockstep_executive SOURCES lockstep_executive_test.cpp LIBS irbl_hal_sim LABEL unit)
irbl_add_test(test_hal_sensor_clock SOURCES sensor_clock_test.cpp LIBS irbl_hal LABEL core)
