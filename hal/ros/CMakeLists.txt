# Optional ROS 1 backend: rosbag replay/record adapters and live topic sources for the
# HAL types. Built only when Debian's ROS 1 packages are installed (`toolchain/install-deps.sh --ros`);
# the core and irbl-flight never depend on it. IRBL_WITH_ROS=OFF skips it even when ROS is present.
option(IRBL_WITH_ROS "Build the ROS 1 bridge and rosbag replay when Debian's ROS packages are found" ON)
# make demo-ros needs the bridge: with IRBL_REQUIRE_ROS a missing ROS package stops the configure.
option(IRBL_REQUIRE_ROS "Fail the configure, naming what is missing, when the ROS 1 bridge cannot be built" OFF)
if(NOT IRBL_WITH_ROS)
  return()
endif()
if(IRBL_REQUIRE_ROS)
  set(irbl_ros_missing_level FATAL_ERROR)
else()
  set(irbl_ros_missing_level STATUS)
endif()

# Debian's ROS CMake configs pull in ament_cmake_core, which runs Python scripts importing
# `ament_package` (python3-ament-package, installed for Debian's /usr/bin/python3 only). Point
# FindPython3 (and catkin's PYTHON_EXECUTABLE) at that interpreter before any ROS package is
# looked up, so configure works whatever python3 comes first on PATH (pyenv, venv).
if(EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
  set(PYTHON_EXECUTABLE /usr/bin/python3)
endif()
# Probe first (cheap, no ament side effects) so a machine without ROS configures silently.
find_file(IRBL_ROSBAG_CONFIG rosbagConfig.cmake PATHS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/rosbag /usr/share/rosbag/cmake
          NO_DEFAULT_PATH)
if(NOT IRBL_ROSBAG_CONFIG)
  message(${irbl_ros_missing_level} "ROS 1 (Debian librosbag-dev) not found: irbl-ros-bridge, rosbag replay and irbl-sim --bag "
                 "are not built (install with: toolchain/install-deps.sh --ros)")
  return()
endif()
set(irbl_ros_ok TRUE)
set(irbl_ros_missing "")
foreach(pkg rosbag roscpp sensor_msgs nav_msgs visualization_msgs std_msgs tf2_msgs)
  find_package(${pkg} QUIET)
  if(NOT ${pkg}_FOUND)
    message(STATUS "ROS 1 package ${pkg} not found: the ROS bridge is not built (toolchain/install-deps.sh --ros)")
    set(irbl_ros_ok FALSE)
    list(APPEND irbl_ros_missing ${pkg})
  endif()
endforeach()
if(NOT irbl_ros_ok)
  message(${irbl_ros_missing_level} "ROS 1 packages not found: ${irbl_ros_missing} (toolchain/install-deps.sh --ros)")
  return()
endif()
message(STATUS "ROS 1 found (rosbag ${rosbag_VERSION}): building irbl_hal_ros, irbl-ros-bridge, irbl-sim --bag")

# All ROS include dirs and libraries behind one interface target, so app/ros and tests need no
# find_package of their own. SYSTEM: ROS/Boost headers are not ours to keep warning-free.
add_library(irbl_ros_deps INTERFACE)
set(irbl_ros_includes ${rosbag_INCLUDE_DIRS} ${roscpp_INCLUDE_DIRS} ${sensor_msgs_INCLUDE_DIRS} ${nav_msgs_INCLUDE_DIRS}
                      ${visualization_msgs_INCLUDE_DIRS} ${std_msgs_INCLUDE_DIRS} ${tf2_msgs_INCLUDE_DIRS})
list(REMOVE_DUPLICATES irbl_ros_includes)
target_include_directories(irbl_ros_deps SYSTEM INTERFACE ${irbl_ros_includes})
target_link_libraries(irbl_ros_deps INTERFACE ${rosbag_LIBRARIES} ${roscpp_LIBRARIES})

# ROS 1's generated message headers do not compile as C++20 (std::allocator<void>::rebind), so the
# ROS-facing code is its own C++17 library behind ROS-free headers; the C++20 side (queues, replay
# wrapper, pipeline users) sees only HAL types.
add_library(irbl_hal_ros_io STATIC ros_msg_convert.cpp rosbag_reader.cpp rosbag_writer.cpp ros_live_sources.cpp)
set_target_properties(irbl_hal_ros_io PROPERTIES CXX_STANDARD 17)
target_include_directories(irbl_hal_ros_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_ros_io PUBLIC irbl_hal irbl_ros_deps)
irbl_warnings(irbl_hal_ros_io)

add_library(irbl_hal_ros STATIC sensor_queues.cpp rosbag_replay.cpp)
target_include_directories(irbl_hal_ros PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(irbl_hal_ros PUBLIC irbl_hal irbl_hal_replay irbl_hal_ros_io)
irbl_warnings(irbl_hal_ros)
