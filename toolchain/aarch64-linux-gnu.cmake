# Cross build for 64-bit ARM boards (e.g. Jetson, RK3588, Raspberry Pi 4/5 on a 64-bit OS) with
# Debian's g++-aarch64-linux-gnu. Target binaries run here under qemu user mode.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)    # host Eigen/CLI11 headers are architecture-free
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64-static;-L;/usr/aarch64-linux-gnu)
# Cortex-A53 class baseline: runs on every ARMv8-A board.
set(CMAKE_CXX_FLAGS_INIT "-mcpu=cortex-a53")
