# Regenerates hil/captures/forest_flight.{pcap,truth.json} into WORK and compares them byte for
# byte with the committed files (the command is the one in hil/README.md).
file(MAKE_DIRECTORY ${WORK})
execute_process(COMMAND ${SYNTH} --world ${CAPTURES}/forest_seed8.world.json
                        --trajectory ${CAPTURES}/forest_flight.trajectory.csv
                        --out ${WORK}/forest_flight.pcap --truth ${WORK}/forest_flight.truth.json
                RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "irbl-lidar-synth failed (${rc})")
endif()
foreach(f forest_flight.pcap forest_flight.truth.json)
  execute_process(COMMAND ${CMAKE_COMMAND} -E compare_files ${WORK}/${f} ${CAPTURES}/${f} RESULT_VARIABLE diff)
  if(NOT diff EQUAL 0)
    message(FATAL_ERROR "${f} differs from the committed capture: regenerate it (hil/README.md)")
  endif()
endforeach()
