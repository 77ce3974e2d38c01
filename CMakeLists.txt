cmake_minimum_required(VERSION 3.25)
project(irbl VERSION 0.1.0 DESCRIPTION "iRBL: communication-free multi-UAV coordination, RT flight module" LANGUAGES CXX)

# ---- options -------------------------------------------------------------------------------------
option(IRBL_BUILD_TESTS "Build GoogleTest unit/property tests" ON)
option(IRBL_BUILD_BENCH "Build Google Benchmark programs" ON)
option(IRBL_WITH_REFERENCE "Build the NLopt-backed reference solvers (irbl_reference)" ON)
option(IRBL_BUILD_APPS "Build the executables under app/" ON)
option(IRBL_SANITIZE "Build with ASan + UBSan" OFF)
option(IRBL_EIGEN_NO_MALLOC_CHECK "Define EIGEN_RUNTIME_NO_MALLOC everywhere (tests can forbid Eigen heap use)" OFF)
option(IRBL_BUILD_FUZZERS "Build the libFuzzer targets of tests/fuzz (clang only; make fuzz-build)" OFF)
option(IRBL_FUZZ_COVERAGE "Build the fuzz corpus replays with llvm-cov instrumentation (clang; scripts/fuzz.sh)" OFF)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

include(cmake/IrblWarnings.cmake)
include(cmake/IrblBuildInfo.cmake)
include(GNUInstallDirs)

if(IRBL_SANITIZE)
  # No vptr check: it needs the RTTI of every polymorphic class, and the RT code has none
  # (irbl_rt_code); a test calling into such a class would not link.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
if(IRBL_EIGEN_NO_MALLOC_CHECK)
  # Must be uniform across every translation unit (Eigen's malloc switch is an inline static).
  add_compile_definitions(EIGEN_RUNTIME_NO_MALLOC)
endif()

if((IRBL_BUILD_FUZZERS OR IRBL_FUZZ_COVERAGE) AND NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "IRBL_BUILD_FUZZERS and IRBL_FUZZ_COVERAGE need clang (libFuzzer, llvm-cov)")
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(IRBL_WITH_REFERENCE)
  find_package(NLopt REQUIRED CONFIG)
endif()
find_package(Threads REQUIRED)
# libsodium: the HMAC-SHA256 of signed odometry messages (hal/odometry_udp). Required on the host;
# the cross sysroots have none, so there the receiver is built without it and refuses a key.
if(CMAKE_CROSSCOMPILING)
  set(IRBL_SODIUM_DEFAULT OFF)
else()
  set(IRBL_SODIUM_DEFAULT ON)
endif()
option(IRBL_WITH_SODIUM "Signed odometry messages with libsodium (pkg-config libsodium)" ${IRBL_SODIUM_DEFAULT})
if(IRBL_WITH_SODIUM)
  find_package(PkgConfig REQUIRED)
  pkg_check_modules(SODIUM REQUIRED IMPORTED_TARGET libsodium)
endif()

add_subdirectory(core)
add_subdirectory(hal)
if(IRBL_BUILD_APPS)
  add_subdirectory(app)
endif()

if(IRBL_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)  # includes tests/fuzz
elseif(IRBL_BUILD_FUZZERS OR IRBL_FUZZ_COVERAGE)
  add_subdirectory(tests/fuzz)  # the fuzz targets alone, without GoogleTest (build/fuzz)
endif()

# ---- install + package config (find_package(irbl) -> irbl::core) ---------------------------------
include(CMakePackageConfigHelpers)
install(EXPORT irblTargets NAMESPACE irbl:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/irbl)
configure_package_config_file(cmake/irblConfig.cmake.in ${CMAKE_BINARY_DIR}/irblConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/irbl)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/irblConfigVersion.cmake COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/irblConfig.cmake ${CMAKE_BINARY_DIR}/irblConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/irbl)

# ---- Debian packages (make package) ---------------------------------------------------------------
include(cmake/IrblPackaging.cmake)
