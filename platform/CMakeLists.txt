# talkface::platform_* — files, display, input. Everything that touches the OS lives here.

# Files: whole reads and atomic writes, errors naming the path; output checks before a slow
# start; UniqueFd (header only); the SIGINT/SIGTERM stop guard.
add_library(talkface_platform_io STATIC io/file_io.cpp io/output_check.cpp io/output_file.cpp
  io/stop_signal_guard.cpp)
add_library(talkface::platform_io ALIAS talkface_platform_io)
target_include_directories(talkface_platform_io PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_io PUBLIC talkface::core)
talkface_warnings(talkface_platform_io)

# Headless EGL, GLES2 render targets and the renderer. Display-backend-neutral: the renderer
# draws into whatever framebuffer is current (an FBO here, a GBM surface on KMS). egl_setup holds
# the EGL start-up steps that platform_kms's EGL on GBM uses too.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TALKFACE_EGL REQUIRED IMPORTED_TARGET egl glesv2)
add_library(talkface_platform_gl STATIC
  gl/driver_pin.cpp
  gl/egl_setup.cpp
  gl/gl_handles.cpp
  gl/gles2_renderer.cpp
  gl/headless_context.cpp
  gl/one_pass_painter.cpp
  gl/overlay_renderer.cpp
  gl/offscreen_target.cpp
)
add_library(talkface::platform_gl ALIAS talkface_platform_gl)
target_include_directories(talkface_platform_gl PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_gl PUBLIC talkface::core PkgConfig::TALKFACE_EGL)
talkface_warnings(talkface_platform_gl)

# Offline video output: Y4M and PNG writers, contact sheets labelled with FreeType.
find_package(PNG REQUIRED)
find_package(Freetype REQUIRED)
find_file(TALKFACE_DEFAULT_FONT DejaVuSans.ttf PATHS /usr/share/fonts/truetype/dejavu
          DOC "Font for contact-sheet labels (Debian package fonts-dejavu-core)" REQUIRED)
add_library(talkface_platform_video STATIC
  video/contact_sheet.cpp
  video/png_writer.cpp
  video/text_painter.cpp
  video/video_container.cpp
  video/y4m_writer.cpp
)
add_library(talkface::platform_video ALIAS talkface_platform_video)
target_include_directories(talkface_platform_video PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_video PUBLIC talkface::core talkface::platform_io PRIVATE PNG::PNG Freetype::Freetype)
target_compile_definitions(talkface_platform_video PRIVATE TALKFACE_DEFAULT_FONT="${TALKFACE_DEFAULT_FONT}")
talkface_warnings(talkface_platform_video)

# The MP4/MKV encoder (TALKFACE_ENCODER, top-level CMakeLists.txt): H.264 through libx264 and AAC
# in libavcodec, muxed by libavformat, the voice resampled by libswresample. A part of its own,
# so that a build without it (the kiosk package) links no FFmpeg and no GPL code. GLOBAL: the
# tests decode its files with the same libraries.
string(TOLOWER "${TALKFACE_ENCODER}" _encoder)
if(NOT _encoder MATCHES "^(auto|on|off)$")
  message(FATAL_ERROR "TALKFACE_ENCODER is '${TALKFACE_ENCODER}': expected auto, on or off")
endif()
if(NOT _encoder STREQUAL "off")
  set(_ffmpeg_modules libavformat libavcodec libswresample libavutil)
  if(_encoder STREQUAL "on")
    pkg_check_modules(TALKFACE_FFMPEG REQUIRED IMPORTED_TARGET GLOBAL ${_ffmpeg_modules})
  else()
    pkg_check_modules(TALKFACE_FFMPEG IMPORTED_TARGET GLOBAL ${_ffmpeg_modules})
  endif()
endif()
if(TALKFACE_FFMPEG_FOUND AND NOT _encoder STREQUAL "off")
  add_library(talkface_platform_encode STATIC encode/media_encoder.cpp)
  add_library(talkface::platform_encode ALIAS talkface_platform_encode)
  target_include_directories(talkface_platform_encode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(talkface_platform_encode PUBLIC talkface::core talkface::platform_video
    PRIVATE PkgConfig::TALKFACE_FFMPEG)
  talkface_warnings(talkface_platform_encode)
  message(STATUS "talkface: the MP4/MKV encoder is built (libavcodec ${TALKFACE_FFMPEG_libavcodec_VERSION}; GPL through libx264)")
else()
  message(STATUS "talkface: no MP4/MKV encoder (TALKFACE_ENCODER=${TALKFACE_ENCODER}): render writes Y4M")
endif()

# make-face's alignment (TALKFACE_MAKE_FACE, top-level CMakeLists.txt): MFCCs through aubio,
# banded DTW, times through the path (docs/make-face.md, Alignment). A part of its own like the
# encoder: the kiosk's package and the cross builds leave it out.
string(TOLOWER "${TALKFACE_MAKE_FACE}" _make_face)
if(NOT _make_face MATCHES "^(auto|on|off)$")
  message(FATAL_ERROR "TALKFACE_MAKE_FACE is '${TALKFACE_MAKE_FACE}': expected auto, on or off")
endif()
if(_make_face STREQUAL "on")
  pkg_check_modules(TALKFACE_AUBIO REQUIRED IMPORTED_TARGET aubio)
elseif(_make_face STREQUAL "auto")
  pkg_check_modules(TALKFACE_AUBIO IMPORTED_TARGET aubio)
endif()
if(TALKFACE_AUBIO_FOUND AND NOT _make_face STREQUAL "off")
  add_library(talkface_platform_align STATIC align/banded_dtw.cpp align/mfcc.cpp align/time_map.cpp)
  add_library(talkface::platform_align ALIAS talkface_platform_align)
  target_include_directories(talkface_platform_align PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(talkface_platform_align PUBLIC talkface::core PRIVATE PkgConfig::TALKFACE_AUBIO)
  talkface_warnings(talkface_platform_align)
  message(STATUS "talkface: make-face's alignment is built (aubio ${TALKFACE_AUBIO_VERSION})")
elseif(_make_face STREQUAL "off")
  message(STATUS "talkface: make-face left out (TALKFACE_MAKE_FACE=off)")
else()
  message(STATUS "talkface: no make-face: pkg-config finds no aubio (Debian package libaubio-dev)")
endif()

# make-face's tracking: the 17 points by pyramidal Lucas-Kanade through OpenCV's video module
# (docs/make-face.md, Tracking), only where make-face is built. Debian's split packages
# (libopencv-video-dev and the core and imgproc ones it pulls) carry no opencv4.pc, which only
# the whole libopencv-dev (some 150 packages) brings: pkg-config first, else by name.
if(TARGET talkface::platform_align)
  pkg_check_modules(TALKFACE_OPENCV QUIET IMPORTED_TARGET opencv4)
  if(TALKFACE_OPENCV_FOUND)
    set(_opencv_libs PkgConfig::TALKFACE_OPENCV)
    set(_opencv_version ${TALKFACE_OPENCV_VERSION})
  else()
    find_path(TALKFACE_OPENCV_INCLUDE_DIR opencv2/video/tracking.hpp PATH_SUFFIXES opencv4
              DOC "OpenCV's headers (Debian package libopencv-video-dev)")
    set(_opencv_libs)
    foreach(_lib opencv_video opencv_imgproc opencv_core)
      find_library(TALKFACE_LIB_${_lib} ${_lib} DOC "OpenCV library (Debian package libopencv-video-dev)")
      list(APPEND _opencv_libs ${TALKFACE_LIB_${_lib}})
    endforeach()
    set(_opencv_version "found by name")
    if(NOT TALKFACE_OPENCV_INCLUDE_DIR OR NOT TALKFACE_LIB_opencv_video OR NOT TALKFACE_LIB_opencv_imgproc
       OR NOT TALKFACE_LIB_opencv_core)
      set(_opencv_libs)
    endif()
  endif()
  if(_opencv_libs)
    add_library(talkface_platform_track STATIC track/point_tracker.cpp track/gray_spool.cpp)
    add_library(talkface::platform_track ALIAS talkface_platform_track)
    target_include_directories(talkface_platform_track PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    if(TALKFACE_OPENCV_INCLUDE_DIR)
      target_include_directories(talkface_platform_track SYSTEM PRIVATE ${TALKFACE_OPENCV_INCLUDE_DIR})
    endif()
    target_link_libraries(talkface_platform_track PUBLIC talkface::core PRIVATE ${_opencv_libs})
    talkface_warnings(talkface_platform_track)
    message(STATUS "talkface: make-face's tracking is built (OpenCV's video module, ${_opencv_version})")
  elseif(_make_face STREQUAL "on")
    message(FATAL_ERROR "TALKFACE_MAKE_FACE=on: no OpenCV video module (Debian package libopencv-video-dev)")
  else()
    message(STATUS "talkface: no make-face: no OpenCV video module (Debian package libopencv-video-dev)")
  endif()
endif()

# make-face's decoding of the recording (docs/make-face.md, Decoding): FFmpeg's demuxers and
# decoders, the pictures to RGBA through libswscale, the sound to the aligner's rate through
# libswresample. Only where make-face is built; its own check, since the encoder's may be off.
# GLOBAL: the tests write their own files (variable frame rate, a display matrix) with them.
if(TARGET talkface::platform_align)
  set(_decode_modules libavformat libavcodec libswresample libswscale libavutil)
  if(_make_face STREQUAL "on")
    pkg_check_modules(TALKFACE_DECODE_FFMPEG REQUIRED IMPORTED_TARGET GLOBAL ${_decode_modules})
  else()
    pkg_check_modules(TALKFACE_DECODE_FFMPEG IMPORTED_TARGET GLOBAL ${_decode_modules})
  endif()
  if(TALKFACE_DECODE_FFMPEG_FOUND)
    add_library(talkface_platform_decode STATIC decode/frame_rotation.cpp decode/media_decoder.cpp)
    add_library(talkface::platform_decode ALIAS talkface_platform_decode)
    target_include_directories(talkface_platform_decode PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
    target_link_libraries(talkface_platform_decode PUBLIC talkface::core
      PRIVATE PkgConfig::TALKFACE_DECODE_FFMPEG)
    talkface_warnings(talkface_platform_decode)
    message(STATUS "talkface: make-face's decoding is built (libavformat ${TALKFACE_DECODE_FFMPEG_libavformat_VERSION})")
  else()
    message(STATUS "talkface: no make-face: FFmpeg's libraries not found (Debian packages libavformat-dev libavcodec-dev libswresample-dev libswscale-dev libavutil-dev)")
  endif()
endif()

# Faces: face.json, key images (PNG via libpng, JPEG via libjpeg-turbo), LabelMe point files,
# validation that lists every problem (docs/face-format.md).
find_package(JPEG REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_library(talkface_platform_face STATIC
  face/face_loader.cpp
  face/face_sheet.cpp
  face/image_io.cpp
  face/json_strict.cpp
  face/labelme.cpp
  face/point_check.cpp
)
add_library(talkface::platform_face ALIAS talkface_platform_face)
target_include_directories(talkface_platform_face PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_face
  PUBLIC talkface::core talkface::platform_video nlohmann_json::nlohmann_json
  PRIVATE talkface::platform_io PNG::PNG JPEG::JPEG)
# On the one file that reads them, so that the other files compile alike in every build folder
# and install prefix (ccache then serves the pkg build from the release build's objects).
set_property(SOURCE face/face_loader.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  TALKFACE_BUILD_FACE_DIR="${PROJECT_BINARY_DIR}/assets/faces/default"
  TALKFACE_INSTALLED_FACE_DIR="${CMAKE_INSTALL_FULL_DATADIR}/talkface/faces/default")
talkface_warnings(talkface_platform_face)

# Frame sources for offline rendering: the GLES2 renderer headless, or the CPU reference; the
# true feature-point positions of their frames (render --points).
add_library(talkface_platform_render STATIC render/frame_source.cpp render/frame_points.cpp)
add_library(talkface::platform_render ALIAS talkface_platform_render)
target_include_directories(talkface_platform_render PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_render PUBLIC talkface::core talkface::platform_gl)
talkface_warnings(talkface_platform_render)

# KMS display: DRM device and output selection, mode choice (pure, kms_mode), atomic
# modesetting with the legacy API as fallback, GBM surface and EGL on GBM, page-flip clock
# (docs/display.md). Public header kms_display.hpp includes no libdrm/GBM headers.
pkg_check_modules(TALKFACE_KMS REQUIRED IMPORTED_TARGET libdrm gbm)
add_library(talkface_platform_kms STATIC
  display/drm_device.cpp
  display/gbm_egl.cpp
  display/kms_atomic.cpp
  display/kms_display.cpp
  display/kms_mode.cpp
)
add_library(talkface::platform_kms ALIAS talkface_platform_kms)
target_include_directories(talkface_platform_kms PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_kms PUBLIC talkface::core talkface::platform_gl talkface::platform_io
  PRIVATE PkgConfig::TALKFACE_KMS)
talkface_warnings(talkface_platform_kms)

# Input: HID keyboards (hidapi, hidraw backend; layouts through libxkbcommon), the GPIO button
# (libgpiod v1), standard input and scripts, behind InputHub and the one InputEvent type
# (docs/input.md). Descriptor parsing, decoding, layouts, repeat and debounce are pure and
# tested without devices.
pkg_check_modules(TALKFACE_INPUT REQUIRED IMPORTED_TARGET hidapi-hidraw libgpiod xkbcommon)
add_library(talkface_platform_input STATIC
  input/button_debouncer.cpp
  input/gpio_button_source.cpp
  input/hid_key_decoder.cpp
  input/hid_keyboard.cpp
  input/hid_keyboard_source.cpp
  input/hid_report_descriptor.cpp
  input/hid_usage_table.cpp
  input/input_hub.cpp
  input/key_repeat.cpp
  input/keyboard_layout.cpp
  input/script_source.cpp
  input/stdin_source.cpp
)
add_library(talkface::platform_input ALIAS talkface_platform_input)
target_include_directories(talkface_platform_input PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_input PUBLIC talkface::core PRIVATE PkgConfig::TALKFACE_INPUT)
talkface_warnings(talkface_platform_input)

# Captions: word wrapping and the caption band (FreeType through video's TextPainter).
add_library(talkface_platform_caption STATIC caption/caption_layout.cpp caption/caption_painter.cpp)
add_library(talkface::platform_caption ALIAS talkface_platform_caption)
target_include_directories(talkface_platform_caption PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_caption PUBLIC talkface::core talkface::platform_video)
talkface_warnings(talkface_platform_caption)

# Sound out: the voice to an ALSA PCM from a thread of its own, the sound's clock (pure,
# sound_clock.hpp) and the fade on stop (docs/speech.md, The clock and the sound device).
pkg_check_modules(TALKFACE_ALSA REQUIRED IMPORTED_TARGET alsa)
add_library(talkface_platform_audio STATIC audio/alsa_output.cpp)
add_library(talkface::platform_audio ALIAS talkface_platform_audio)
target_include_directories(talkface_platform_audio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED)
target_link_libraries(talkface_platform_audio PUBLIC talkface::core Threads::Threads
  PRIVATE PkgConfig::TALKFACE_ALSA)
talkface_warnings(talkface_platform_audio)

# Service manager: readiness, status and the watchdog through sd_notify (libsystemd), for the
# Type=notify unit in packaging/. Does nothing when not started by systemd.
pkg_check_modules(TALKFACE_SYSTEMD REQUIRED IMPORTED_TARGET libsystemd)
add_library(talkface_platform_service STATIC service/service_notifier.cpp)
add_library(talkface::platform_service ALIAS talkface_platform_service)
target_include_directories(talkface_platform_service PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_service PUBLIC talkface::platform_io PRIVATE PkgConfig::TALKFACE_SYSTEMD)
talkface_warnings(talkface_platform_service)

# The control socket (docs/control.md): the line protocol (pure: lines to typed requests,
# replies and events as lines; nlohmann-json) and the non-blocking Unix socket server the frame
# loop polls.
add_library(talkface_platform_control STATIC
  control/control_protocol.cpp
  control/control_server.cpp
  control/line_reader.cpp
)
add_library(talkface::platform_control ALIAS talkface_platform_control)
target_include_directories(talkface_platform_control PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_platform_control
  PUBLIC talkface::core talkface::platform_io nlohmann_json::nlohmann_json)
talkface_warnings(talkface_platform_control)

# Speech: the Flite voice (built-in slt, awb, rms, kal16 or a .flitevox file), its phone set
# mapped onto the 39 phonemes, the user's pronunciation file (docs/speech.md). Debian's
# flite1-dev has no pkg-config file: the headers and libraries are found by name, in the
# target's multiarch folders when cross-building.
find_path(TALKFACE_FLITE_INCLUDE_DIR flite.h PATH_SUFFIXES flite REQUIRED
          DOC "Flite's headers (Debian package flite1-dev)")
# The voices themselves are opened when asked for (speech/flite_voice.cpp says why), so only
# the engine and the US English language and lexicon are linked.
set(TALKFACE_FLITE_LIBRARIES ${CMAKE_DL_LIBS})
foreach(_lib flite_usenglish flite_cmulex flite)
  find_library(TALKFACE_LIB_${_lib} ${_lib} REQUIRED DOC "Flite library (Debian package flite1-dev)")
  list(APPEND TALKFACE_FLITE_LIBRARIES ${TALKFACE_LIB_${_lib}})
endforeach()
add_library(talkface_platform_speech STATIC
  speech/flite_phones.cpp
  speech/flite_voice.cpp
  speech/pronunciation_file.cpp
  speech/wav_writer.cpp
)
add_library(talkface::platform_speech ALIAS talkface_platform_speech)
target_include_directories(talkface_platform_speech PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(talkface_platform_speech SYSTEM PRIVATE ${TALKFACE_FLITE_INCLUDE_DIR})
target_link_libraries(talkface_platform_speech PUBLIC talkface::core PRIVATE talkface::platform_io
  ${TALKFACE_FLITE_LIBRARIES})
talkface_warnings(talkface_platform_speech)

# make-face's own part (docs/make-face.md): the label file, the key images (cropped and scaled
# by OpenCV's imgproc, brightness matched, the eye region's change) and the face folder written
# whole. Only where every part of make-face is built: alignment, decoding, tracking.
if(TARGET talkface::platform_align AND TARGET talkface::platform_decode AND TARGET talkface::platform_track)
  add_library(talkface_platform_makeface STATIC
    makeface/face_folder.cpp makeface/key_image.cpp makeface/label_points.cpp)
  add_library(talkface::platform_makeface ALIAS talkface_platform_makeface)
  target_include_directories(talkface_platform_makeface PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  if(TALKFACE_OPENCV_INCLUDE_DIR)
    target_include_directories(talkface_platform_makeface SYSTEM PRIVATE ${TALKFACE_OPENCV_INCLUDE_DIR})
  endif()
  target_link_libraries(talkface_platform_makeface
    PUBLIC talkface::core talkface::platform_align talkface::platform_decode talkface::platform_track
    PRIVATE talkface::platform_face talkface::platform_video talkface::platform_io
      nlohmann_json::nlohmann_json ${_opencv_libs})
  talkface_warnings(talkface_platform_makeface)
endif()
