# Cross-compiling for 32-bit ARM boards (Debian armhf: ARMv7, hard float) over Debian
# multiarch: the target's libraries and -dev packages are installed as NAME:armhf into the
# machine's own /usr (scripts/install-cross.sh), so there is no separate sysroot folder.
#
#   cmake --preset armhf          (or: -DCMAKE_TOOLCHAIN_FILE=toolchains/arm-linux-gnueabihf.cmake)
#
# Compiler and search settings only; what talkface builds is the same on every target.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR arm)
set(CMAKE_LIBRARY_ARCHITECTURE arm-linux-gnueabihf)

set(CMAKE_C_COMPILER arm-linux-gnueabihf-gcc)
set(CMAKE_CXX_COMPILER arm-linux-gnueabihf-g++)

# Search the target's multiarch folders (/usr/lib/arm-linux-gnueabihf through
# CMAKE_LIBRARY_ARCHITECTURE, /usr/arm-linux-gnueabihf for the cross C library) for libraries,
# headers and CMake packages; programs (pkg-config, the build machine's tools) are the build
# machine's own.
set(CMAKE_FIND_ROOT_PATH /usr/arm-linux-gnueabihf /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config must see only the target's .pc files, never the build machine's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/arm-linux-gnueabihf/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

# Tests (and gtest_discover_tests) run the target's binaries through qemu-user. Plain qemu-arm
# finds the target's loader (/lib/ld-linux-armhf.so.3) and libraries at their multiarch paths,
# and llvmpipe's EGL works under it; no `-L` (with it, qemu-aarch64 hangs in eglCreateContext).
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-arm)
