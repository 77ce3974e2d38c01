# ROS 1 tools: irbl-sim --bag, irbl-ros-bridge, the RViz config. Added by app/ only
# when hal/ros found Debian's ROS packages. ROS-facing sources are C++17 (ROS 1 message headers
# do not compile as C++20); pipeline-facing sources are C++20; they meet through ROS-free headers.
add_library(irbl_ros_fig6 STATIC fig6_markers.cpp fig6_bag_writer.cpp fig6_publisher.cpp)
set_target_properties(irbl_ros_fig6 PROPERTIES CXX_STANDARD 17)
target_include_directories(irbl_ros_fig6 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irbl_ros_fig6 PUBLIC irbl_hal_ros_io)
irbl_warnings(irbl_ros_fig6)

add_library(irbl_ros_pipeline STATIC pipeline_view.cpp lockstep_runner.cpp)
target_include_directories(irbl_ros_pipeline PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irbl_ros_pipeline PUBLIC irbl_core irbl_hal irbl_hal_ros)
irbl_warnings(irbl_ros_pipeline)

# irbl-sim --bag: the recorder behind the simulator's StepRecorder hook.
if(TARGET irbl-sim)
  add_library(irbl_ros_sim_recorder STATIC sim_bag_recorder.cpp)
  target_include_directories(irbl_ros_sim_recorder PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(irbl_ros_sim_recorder PUBLIC irbl_simulator PRIVATE irbl_ros_pipeline irbl_ros_fig6)
  irbl_warnings(irbl_ros_sim_recorder)
  target_link_libraries(irbl-sim PRIVATE irbl_ros_sim_recorder)
  target_compile_definitions(irbl-sim PRIVATE IRBL_HAVE_ROS=1)
endif()

# irbl-ros-bridge: live topics in (HAL backend hal/ros), the same lockstep pipeline, markers out.
add_executable(irbl-ros-bridge bridge_main.cpp)
target_link_libraries(irbl-ros-bridge PRIVATE irbl_ros_pipeline irbl_ros_fig6 irbl_hal_ros CLI11::CLI11)
irbl_warnings(irbl-ros-bridge)
install(TARGETS irbl-ros-bridge RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES irbl.rviz DESTINATION ${CMAKE_INSTALL_DATADIR}/irbl)

# irbl-odom-forward: Point-LIO's nav_msgs/Odometry to irbl-flight's UDP odometry message (the
# forwarder is C++20 and ROS-free; the node is C++17 for the ROS 1 message headers).
add_library(irbl_ros_odom_forward STATIC odometry_forwarder.cpp)
target_include_directories(irbl_ros_odom_forward PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irbl_ros_odom_forward PUBLIC irbl_hal Eigen3::Eigen PRIVATE irbl_hal_odometry_udp irbl_hal_linux_odometry)
if(TARGET irbl_hal_odometry_auth)  # --key: signed messages
  target_compile_definitions(irbl_ros_odom_forward PRIVATE IRBL_HAVE_ODOMETRY_AUTH=1)
endif()
irbl_warnings(irbl_ros_odom_forward)
add_executable(irbl-odom-forward odom_forward_main.cpp)
set_target_properties(irbl-odom-forward PROPERTIES CXX_STANDARD 17)
target_link_libraries(irbl-odom-forward PRIVATE irbl_ros_odom_forward irbl_hal_ros_io CLI11::CLI11)
irbl_warnings(irbl-odom-forward)
install(TARGETS irbl-odom-forward RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
