# Executables that wire a HAL backend to the core. Command lines, config files, reports live here.
find_package(CLI11 QUIET CONFIG)
if(NOT CLI11_FOUND)
  # Debian's libcli11-dev is header-only; fall back to the header when its CMake config is absent.
  find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
  add_library(CLI11::CLI11 INTERFACE IMPORTED)
  target_include_directories(CLI11::CLI11 INTERFACE ${CLI11_INCLUDE_DIR})
endif()

# toml++ (config files) is used header-only: Debian builds its library for the host only.
find_path(TOMLPP_INCLUDE_DIR toml++/toml.h REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED CONFIG)

# Build identity (--version; the head of every log and report).
configure_file(common/build_info.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp @ONLY)
# The git revision is rewritten at every build (only when it changed), not only at configure.
set(IRBL_GIT_REVISION_CPP ${CMAKE_CURRENT_BINARY_DIR}/git_revision.cpp)
set(IRBL_GIT_REVISION_ARGS -DSRC_DIR=${PROJECT_SOURCE_DIR} -DOUT=${IRBL_GIT_REVISION_CPP}
    -P ${PROJECT_SOURCE_DIR}/cmake/IrblGitRevision.cmake)
execute_process(COMMAND ${CMAKE_COMMAND} ${IRBL_GIT_REVISION_ARGS})
add_custom_target(irbl_git_revision COMMAND ${CMAKE_COMMAND} ${IRBL_GIT_REVISION_ARGS}
                  BYPRODUCTS ${IRBL_GIT_REVISION_CPP} COMMENT "git revision" VERBATIM)
add_library(irbl_app_common STATIC ${CMAKE_CURRENT_BINARY_DIR}/build_info.cpp ${IRBL_GIT_REVISION_CPP}
            common/pipeline_parameters.cpp)
add_dependencies(irbl_app_common irbl_git_revision)
target_include_directories(irbl_app_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
target_link_libraries(irbl_app_common PUBLIC irbl_core CLI11::CLI11 nlohmann_json::nlohmann_json)

# The flight configuration file (TOML), validated against the cell parameters.
if(TARGET irbl_core_cell)
  add_library(irbl_flight_config STATIC common/flight_config.cpp common/flight_config_keys.cpp)
  target_include_directories(irbl_flight_config PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
  target_include_directories(irbl_flight_config SYSTEM PRIVATE ${TOMLPP_INCLUDE_DIR})
  target_link_libraries(irbl_flight_config PUBLIC irbl_core)
  irbl_warnings(irbl_flight_config)
endif()
irbl_warnings(irbl_app_common)

add_executable(irbl-selfcheck selfcheck_main.cpp)
target_link_libraries(irbl-selfcheck PRIVATE irbl_app_common irbl_core)
irbl_warnings(irbl-selfcheck)
install(TARGETS irbl-selfcheck RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

add_library(irbl_flight_log STATIC flight_log_reader.cpp)
target_include_directories(irbl_flight_log PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(irbl_flight_log PUBLIC irbl_hal)
irbl_warnings(irbl_flight_log)

add_executable(irbl-logconv logconv_main.cpp)
target_link_libraries(irbl-logconv PRIVATE irbl_flight_log irbl_app_common)
irbl_warnings(irbl-logconv)
install(TARGETS irbl-logconv RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# World and physics models (simulator and SITL), the simulator and experiment runner, the flight binary.
add_subdirectory(models)
option(IRBL_BUILD_SIMULATOR "Build irbl-sim (host tool; off in cross builds)" ON)
if(IRBL_BUILD_SIMULATOR AND TARGET irbl_core_pipeline)
  add_subdirectory(simulator)
endif()
if(TARGET irbl_flight_config AND TARGET irbl_core_pipeline AND TARGET irbl_hal_sim)
  add_subdirectory(flight)
endif()
add_subdirectory(esc_sim)  # irbl-esc-sim, irbl-can-loadtest, irbl-candump-tool

# ---- irbl-odom-send (external odometry UDP sender for tests) --------------------------------------
add_executable(irbl-odom-send odom_send_main.cpp)
target_link_libraries(irbl-odom-send PRIVATE irbl_app_common irbl_hal_odometry_udp irbl_hal_linux_odometry)
if(TARGET irbl_hal_odometry_auth)  # --key: signed messages
  target_compile_definitions(irbl-odom-send PRIVATE IRBL_HAVE_ODOMETRY_AUTH=1)
endif()
irbl_warnings(irbl-odom-send)
add_subdirectory(livox)  # Livox MID-360 tools
# Optional ROS 1 tools: only when hal/ros found Debian's ROS packages.
if(TARGET irbl_hal_ros AND TARGET irbl_core_pipeline)
  add_subdirectory(ros)
endif()
