# ROS 1 backend tests (LABEL ros): only configured when hal/ros found Debian's ROS packages.
# Message-level tests are C++17 (ROS 1 message headers do not compile as C++20).
irbl_add_test(test_ros_convert SOURCES ros_convert_test.cpp LIBS irbl_hal_ros_io LABEL ros)
set_target_properties(test_ros_convert PROPERTIES CXX_STANDARD 17)
irbl_add_test(test_ros_bag SOURCES rosbag_reader_test.cpp LIBS irbl_hal_ros_io LABEL ros)
set_target_properties(test_ros_bag PROPERTIES CXX_STANDARD 17)
if(TARGET irbl_ros_pipeline)
  irbl_add_test(test_ros_roundtrip SOURCES bag_roundtrip_test.cpp LIBS irbl_ros_pipeline irbl_sim_models irbl_core LABEL ros)
endif()

# Live bridge: roscore + rosbag play + irbl-ros-bridge + a marker subscriber (tests/ros/live_bridge_test.sh).
if(TARGET irbl-ros-bridge AND TARGET irbl-sim)
  add_executable(irbl_marker_listener marker_listener.cpp)
  set_target_properties(irbl_marker_listener PROPERTIES CXX_STANDARD 17)
  target_link_libraries(irbl_marker_listener PRIVATE irbl_ros_deps)
  irbl_warnings(irbl_marker_listener)
  add_test(NAME ros_live_bridge
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/live_bridge_test.sh $<TARGET_FILE:irbl-sim> $<TARGET_FILE:irbl-ros-bridge>
            $<TARGET_FILE:irbl_marker_listener> ${CMAKE_CURRENT_BINARY_DIR}/live_bridge)
  set_tests_properties(ros_live_bridge PROPERTIES LABELS ros TIMEOUT 240 SKIP_RETURN_CODE 77 RUN_SERIAL ON)
endif()

# irbl-flight --hal replay --rosbag on a bag recorded by irbl-sim --bag (tests/ros/flight_rosbag_test.sh).
if(TARGET irbl-flight AND TARGET irbl-sim)
  add_test(NAME ros_flight_rosbag
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/flight_rosbag_test.sh $<TARGET_FILE:irbl-sim> $<TARGET_FILE:irbl-flight>
            ${CMAKE_CURRENT_BINARY_DIR}/flight_rosbag)
  set_tests_properties(ros_flight_rosbag PROPERTIES LABELS ros TIMEOUT 240 RUN_SERIAL ON)
endif()

if(TARGET irbl_ros_odom_forward)
  irbl_add_test(test_ros_odometry_forwarder SOURCES odometry_forwarder_test.cpp LIBS irbl_ros_odom_forward LABEL ros)
endif()
# irbl-odom-forward on a played bag, checked by an independent decoder and transform (tests/ros/odom_forward_test.sh).
if(TARGET irbl-odom-forward AND TARGET irbl-sim)
  add_test(NAME ros_odom_forward
    COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/odom_forward_test.sh $<TARGET_FILE:irbl-sim> $<TARGET_FILE:irbl-odom-forward>
            ${CMAKE_CURRENT_BINARY_DIR}/odom_forward)
  set_tests_properties(ros_odom_forward PROPERTIES LABELS ros TIMEOUT 240 SKIP_RETURN_CODE 77 RUN_SERIAL ON)
endif()
