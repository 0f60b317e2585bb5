find_package(benchmark REQUIRED)

# render_bench: GLES2 renderer vs a bare two-texture blend, and the CPU renderer; prints figures.
# It speaks its sentence with the app's pipeline (talkface::app_speech) and draws the generated
# default face.
add_executable(render_bench render_bench.cpp)
target_link_libraries(render_bench PRIVATE talkface::platform_render talkface::platform_face talkface::platform_io
  talkface::app_speech)
target_compile_definitions(render_bench PRIVATE TALKFACE_BUILD_ASSETS_DIR="${PROJECT_BINARY_DIR}/assets")
add_dependencies(render_bench talkface_lexicon talkface_lts_assets talkface_default_face)
talkface_warnings(render_bench)
# one_pass_table: one pass vs per-key passes vs the CPU reference, grouped by the pairs' spread:
# the table that chooses the one-pass bound (docs/rendering.md).
add_executable(one_pass_table one_pass_table.cpp)
target_link_libraries(one_pass_table PRIVATE talkface::platform_render talkface::platform_face
  talkface::app_speech)
target_compile_definitions(one_pass_table PRIVATE TALKFACE_BUILD_ASSETS_DIR="${PROJECT_BINARY_DIR}/assets")
add_dependencies(one_pass_table talkface_lexicon talkface_lts_assets talkface_default_face)
talkface_warnings(one_pass_table)

# text_bench: lexicon load, both data files mapped (platform_io) against read, normalisation,
# text -> track for a 200-character sentence.
add_executable(text_bench text_bench.cpp)
target_link_libraries(text_bench PRIVATE talkface::core talkface::platform_io benchmark::benchmark)
target_compile_definitions(text_bench PRIVATE TALKFACE_BUILD_ASSETS_DIR="${PROJECT_BINARY_DIR}/assets")
add_dependencies(text_bench talkface_lexicon talkface_lts_assets)
talkface_warnings(text_bench)

# speech_bench: text → first sample of Flite's voice (5 and 60 words), each voice's rate and
# real-time factor (docs/speech.md).
add_executable(speech_bench speech_bench.cpp)
target_link_libraries(speech_bench PRIVATE talkface::app_speech benchmark::benchmark)
target_compile_definitions(speech_bench PRIVATE TALKFACE_BUILD_ASSETS_DIR="${PROJECT_BINARY_DIR}/assets")
add_dependencies(speech_bench talkface_lexicon talkface_lts_assets)
talkface_warnings(speech_bench)

# lts_bench: letter-to-sound decoding per word (held-out and long words) and model load time.
add_executable(lts_bench lts_bench.cpp)
target_link_libraries(lts_bench PRIVATE talkface::core benchmark::benchmark)
target_compile_definitions(lts_bench PRIVATE TALKFACE_BUILD_ASSETS_DIR="${PROJECT_BINARY_DIR}/assets")
add_dependencies(lts_bench talkface_lts_assets)
talkface_warnings(lts_bench)

# warp_bench: precompute of 27 keys, frame sampler, CPU reference frame, dense per-pixel RBF
# baseline and the mesh/dense ratio; warp_kernel_table: the measured kernel table of docs/warp.md.
# Both use the synthetic test face of the tests.
add_executable(warp_bench warp_bench.cpp ${PROJECT_SOURCE_DIR}/tests/core/test_face.cpp)
target_include_directories(warp_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_link_libraries(warp_bench PRIVATE talkface::core benchmark::benchmark)
talkface_warnings(warp_bench)
add_executable(warp_kernel_table warp_kernel_table.cpp ${PROJECT_SOURCE_DIR}/tests/core/test_face.cpp)
target_include_directories(warp_kernel_table PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_link_libraries(warp_kernel_table PRIVATE talkface::core)
talkface_warnings(warp_kernel_table)

# control_frames_bench: a headless kiosk's frame intervals idle and with 8 clients flooding its
# control socket (docs/control.md); runs the talkface binary.
add_executable(control_frames_bench control_frames_bench.cpp)
target_compile_definitions(control_frames_bench PRIVATE TALKFACE_BIN="$<TARGET_FILE:talkface>"
  TALKFACE_BUILD_ASSETS_DIR="${PROJECT_BINARY_DIR}/assets")
target_include_directories(control_frames_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/app)
add_dependencies(control_frames_bench talkface)
talkface_warnings(control_frames_bench)

# motion_bench: track sample + frame description + head pose per frame (docs/motion.md).
add_executable(motion_bench motion_bench.cpp ${PROJECT_SOURCE_DIR}/tests/core/test_face.cpp)
target_include_directories(motion_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/core)
target_link_libraries(motion_bench PRIVATE talkface::core benchmark::benchmark)
talkface_warnings(motion_bench)

# align_bench: make-face's alignment on a minute of sound: MFCCs (aubio) and the banded DTW at
# three bands (docs/make-face.md, Alignment). Only where TALKFACE_MAKE_FACE builds it.
if(TARGET talkface::platform_align)
  add_executable(align_bench align_bench.cpp)
  target_link_libraries(align_bench PRIVATE talkface::platform_align talkface::app_speech
    benchmark::benchmark)
  target_compile_definitions(align_bench PRIVATE TALKFACE_BUILD_ASSETS_DIR="${PROJECT_BINARY_DIR}/assets")
  add_dependencies(align_bench talkface_lexicon talkface_lts_assets)
  talkface_warnings(align_bench)
endif()

# track_bench: make-face's tracking on a rendered video against render --points's true points
# (docs/make-face.md, Tracking). Only where make-face's tracking is built.
if(TARGET talkface::platform_track)
  add_executable(track_bench track_bench.cpp)
  target_link_libraries(track_bench PRIVATE talkface::platform_track talkface::platform_face)
  talkface_warnings(track_bench)
endif()

# decode_bench: make-face's decoding of a one-minute 1280x720 30 fps H.264 recording, which it
# writes with MediaEncoder (docs/make-face.md, Decoding). Where decoding and the encoder are built.
if(TARGET talkface::platform_decode AND TARGET talkface::platform_encode)
  add_executable(decode_bench decode_bench.cpp)
  target_link_libraries(decode_bench PRIVATE talkface::platform_decode talkface::platform_encode)
  talkface_warnings(decode_bench)
endif()
