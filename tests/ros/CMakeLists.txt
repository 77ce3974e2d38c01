# ROS 1 backend tests (LABEL ros): only configured when hal/ros found Debian's ROS packages.
# Message-level tests are C++17 (ROS 1 message headers do not compile as C++20).
irbl_add_test(test_ros_convert SOURCES ros_convert_test.cpp LIBS irbl_hal_ros_io LABEL ros)
set_target_properties(test_ros_convert PROPERTIES CXX_STANDARD 17)
irbl_add_test(test_ros_bag SOURCES rosbag_reader_test.cpp LIBS irbl_hal_ros_io LABEL ros)
set_target_properties(test_ros_bag PROPERTIES CXX_STANDARD 17)
if(TARGET irbl_ros_pipeline)
  irbl_add_test(test_ros_roundtrip SOURCES bag_roundtrip_test.cpp LIBS irbl_ros_pipeline irbl_hal_sim irbl_core LABEL ros)
endif()
