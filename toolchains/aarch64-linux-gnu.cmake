# Cross-compiling for 64-bit ARM boards (Debian arm64) over Debian multiarch: the target's
# libraries and -dev packages are installed as NAME:arm64 into the machine's own /usr
# (scripts/install-cross.sh), so there is no separate sysroot folder.
#
#   cmake --preset arm64          (or: -DCMAKE_TOOLCHAIN_FILE=toolchains/aarch64-linux-gnu.cmake)
#
# Compiler and search settings only; what talkface builds is the same on every target.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR aarch64)
set(CMAKE_LIBRARY_ARCHITECTURE aarch64-linux-gnu)

set(CMAKE_C_COMPILER aarch64-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER aarch64-linux-gnu-g++)

# Search the target's multiarch folders (/usr/lib/aarch64-linux-gnu through
# CMAKE_LIBRARY_ARCHITECTURE, /usr/aarch64-linux-gnu for the cross C library) for libraries,
# headers and CMake packages; programs (pkg-config, the build machine's tools) are the build
# machine's own.
set(CMAKE_FIND_ROOT_PATH /usr/aarch64-linux-gnu /)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

# pkg-config must see only the target's .pc files, never the build machine's.
set(ENV{PKG_CONFIG_LIBDIR} /usr/lib/aarch64-linux-gnu/pkgconfig:/usr/share/pkgconfig)
set(ENV{PKG_CONFIG_PATH} "")

# Tests (and gtest_discover_tests) run the target's binaries through qemu-user. Plain
# qemu-aarch64 finds the target's loader and libraries at their multiarch paths; do not add
# `-L /usr/aarch64-linux-gnu`: with it llvmpipe hangs inside eglCreateContext.
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-aarch64)
