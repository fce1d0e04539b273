# Cross build for 64-bit ARM Linux boards (Cortex-A53: Raspberry Pi 3, Orange Pi Zero 3) with
# Debian's g++-aarch64-linux-gnu. Tests run under qemu-aarch64 (Debian qemu-user), so `ctest`
# in a cross build directory executes every test as aarch64 code.
#
#   cmake -S . -B build-host && cmake --build build-host --target xfeat-codegen
#   cmake -S . -B build-a64 -DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake \
#         -DXFEAT_HOST_CODEGEN=$PWD/build-host/bin/xfeat-codegen
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)
set(XFEAT_CPU_FLAGS "-mcpu=cortex-a53" CACHE STRING "Target CPU tuning")
set(CMAKE_C_FLAGS_INIT "${XFEAT_CPU_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${XFEAT_CPU_FLAGS}")

set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE BOTH)   # header-only packages (GoogleTest sources, Eigen)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# Cortex-A53 is what we tune for; qemu's default "max" CPU would advertise extensions it lacks.
# LD_LIBRARY_PATH=/lib (qemu maps it to the -L prefix) makes the cross ld.so load the cross libc
# beside it: its default multiarch path would otherwise find /lib/aarch64-linux-gnu's libc6:arm64
# (installed for libpng/libjpeg), a different glibc build, and threads and fork then hang.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64;-cpu;cortex-a53;-L;/usr/aarch64-linux-gnu;-E;LD_LIBRARY_PATH=/lib)
