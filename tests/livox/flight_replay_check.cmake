# irbl-flight --hal replay on the committed capture: the run ends with the capture, every packet
# of the ground truth is accepted by the parser, the map group ran on the frames, nothing was
# allocated after init, and the flight log was written.
execute_process(COMMAND ${FLIGHT} --hal replay --lidar ${CAPTURES}/forest_flight.pcap
                        --trajectory ${CAPTURES}/forest_flight.trajectory.csv --duration 30
                        --timing-report ${WORK}/replay_report.json --log ${WORK}/replay_flight.bin
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "irbl-flight --hal replay failed (${rc})")
endif()
file(READ ${WORK}/replay_report.json rep)
file(READ ${CAPTURES}/forest_flight.truth.json truth)
string(JSON finished GET "${rep}" replay finished)
string(JSON accepted GET "${rep}" replay parser accepted)
string(JSON frames GET "${rep}" replay assembler frames)
string(JSON allocs GET "${rep}" allocations_after_init)
string(JSON records GET "${rep}" log_records)
string(JSON pp GET "${truth}" point_packets)
string(JSON ip GET "${truth}" imu_packets)
string(JSON nwin LENGTH "${truth}" windows)
math(EXPR want "${pp} + ${ip}")
set(map_runs 0)
string(JSON ntasks LENGTH "${rep}" tasks)
math(EXPR last "${ntasks} - 1")
foreach(i RANGE ${last})
  string(JSON name GET "${rep}" tasks ${i} name)
  if(name STREQUAL "map")
    string(JSON map_runs GET "${rep}" tasks ${i} runs)
  endif()
endforeach()
message(STATUS "replay: finished=${finished} accepted=${accepted}/${want} frames=${frames}/${nwin} map runs=${map_runs} allocs=${allocs} log=${records}")
if(NOT finished OR NOT accepted EQUAL want OR NOT frames EQUAL nwin OR map_runs LESS 5 OR NOT allocs EQUAL 0 OR records EQUAL 0)
  message(FATAL_ERROR "irbl-flight --hal replay did not run the capture through the pipeline as expected")
endif()
