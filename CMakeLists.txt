cmake_minimum_required(VERSION 3.25)
project(talkface VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Real-time talking-face player for kiosks and embedded boards")

# Options default from "am I the top-level project" (fmt's habit), so that talkface can be
# embedded without dragging its tests along.
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(TALKFACE_TOP_LEVEL ON)
else()
  set(TALKFACE_TOP_LEVEL OFF)
endif()
option(TALKFACE_BUILD_TESTS "Build the test suite" ${TALKFACE_TOP_LEVEL})
option(TALKFACE_BUILD_BENCHMARKS "Build the benchmark programs" ${TALKFACE_TOP_LEVEL})
option(TALKFACE_INSTALL_CORE "Install talkface::core: headers, library, CMake package, .pc"
       ${TALKFACE_TOP_LEVEL})
option(TALKFACE_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(TALKFACE_FUZZ "Build the libFuzzer targets in fuzz/ (clang; instruments the whole build)" OFF)
# The MP4/MKV encoder of `render --out F.mp4` (platform/encode, FFmpeg with libx264: GPL).
# auto: built when pkg-config finds FFmpeg's libraries; on: the configure fails without them;
# off: not built (the package presets: the kiosk package needs no FFmpeg). docs/packaging.md.
set(TALKFACE_ENCODER auto CACHE STRING "MP4/MKV encoder through FFmpeg: auto, on or off")
set_property(CACHE TALKFACE_ENCODER PROPERTY STRINGS auto on off)
# make-face's parts (platform/align: MFCCs through aubio, banded DTW; docs/make-face.md), which
# the kiosk never runs. auto: built when pkg-config finds aubio; on: the configure fails
# without it; off: not built (the package and cross presets).
set(TALKFACE_MAKE_FACE auto CACHE STRING "make-face (aubio for the alignment): auto, on or off")
set_property(CACHE TALKFACE_MAKE_FACE PROPERTY STRINGS auto on off)
set(TALKFACE_CMUDICT "/usr/share/pocketsphinx/model/en-us/cmudict-en-us.dict"
    CACHE FILEPATH "CMUdict source file (Debian package pocketsphinx-en-us)")

# ccache, when it is installed (scripts/debian-packages.txt lists it). With the source folder as
# its base, objects are shared between build folders of one tree: the CI's pkg build takes the
# release build's, and a second preset costs little more than its link. TALKFACE_CCACHE=OFF, or
# a CMAKE_CXX_COMPILER_LAUNCHER of one's own, to do without.
option(TALKFACE_CCACHE "Compile through ccache when it is installed" ON)
if(TALKFACE_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(TALKFACE_CCACHE_PROGRAM ccache)
  if(TALKFACE_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER
        ${CMAKE_COMMAND} -E env CCACHE_BASEDIR=${PROJECT_SOURCE_DIR} ${TALKFACE_CCACHE_PROGRAM})
  endif()
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(GNUInstallDirs)
# Install rules without a component are the kiosk's (`runtime`: binary, data, unit, config);
# the core library's headers and CMake package are `dev` (core/CMakeLists.txt).
set(CMAKE_INSTALL_DEFAULT_COMPONENT_NAME runtime)
list(APPEND CMAKE_MODULE_PATH ${PROJECT_SOURCE_DIR}/cmake)
include(TalkfaceWarnings)

if(TALKFACE_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
  add_compile_definitions(TALKFACE_SANITIZE_BUILD=1)  # platform/gl/driver_pin.cpp
endif()

# Fuzzing (scripts/fuzz.sh): every library is built with libFuzzer's coverage hooks and ASan +
# UBSan, so that the fuzz targets in fuzz/ see the real parsers instrumented.
if(TALKFACE_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "TALKFACE_FUZZ needs clang (libFuzzer): CXX=clang++ cmake ... (scripts/fuzz.sh)")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

# Build-time tools (lexicon compiler, letter-to-sound trainer, face generator) run on the build
# machine. When cross-compiling they come from a native build given by TALKFACE_HOST_TOOLS_DIR.
# A native build may use it too: the debug-asan preset takes the release build's tools, since
# training the letter-to-sound model at -O0 under ASan would take most of CI's time.
set(TALKFACE_HOST_TOOLS_DIR "" CACHE PATH "Folder with native build tools (cross builds, sanitizer builds)")

add_subdirectory(core)
# A cross build does not build them for the target: talkface_host_tool() declares the native ones.
if(NOT CMAKE_CROSSCOMPILING AND NOT TALKFACE_HOST_TOOLS_DIR)
  add_subdirectory(tools)
endif()
add_subdirectory(assets)
add_subdirectory(platform)
add_subdirectory(firmware_app)

if(TALKFACE_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(TALKFACE_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(TALKFACE_FUZZ)
  add_subdirectory(fuzz)
endif()

# Debian package (CPack): binary, data, config, systemd unit, udev rules (packaging/).
add_subdirectory(packaging)
