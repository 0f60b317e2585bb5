# talkface::core — the method, in two halves that follow the data flow:
#   text/  text to timed visemes: normaliser, lexicon, letter-to-sound, phonemizer, timing, track
#   warp/  faces to frames: RBF warps, meshes, the displacement bank, the sampler, CPU renderer
# and what both share (include/talkface/core: Result, UTF-8, visemes, images).
# The standard library and Eigen only: no OS, GL or device headers; time is a parameter.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(talkface_core STATIC
  src/utf8.cpp
  src/viseme.cpp
  text/src/cmudict_reader.cpp
  text/src/letter_to_sound.cpp
  text/src/lexicon.cpp
  text/src/number_words.cpp
  text/src/phoneme.cpp
  text/src/phonemizer.cpp
  text/src/text_normalizer.cpp
  text/src/text_normalizer_scanner.cpp
  text/src/timing_model.cpp
  text/src/track.cpp
  warp/src/cpu_renderer.cpp
  warp/src/displacement_bank.cpp
  warp/src/face_mesh.cpp
  warp/src/face_model.cpp
  warp/src/face_point_nodes.cpp
  warp/src/fold_check.cpp
  warp/src/frame_sampler.cpp
  warp/src/mouth_layout.cpp
  warp/src/rbf_warp.cpp
  warp/src/warp_metrics.cpp
)
add_library(talkface::core ALIAS talkface_core)
target_include_directories(talkface_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/text/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/warp/include>)
target_link_libraries(talkface_core PUBLIC Eigen3::Eigen)
# The core never throws: failures come back as Result<T>. Eigen is told not to use exceptions
# either, and asserts stay off in release builds.
target_compile_options(talkface_core PRIVATE -fno-exceptions)
# No fused multiply-adds: GCC fuses them on aarch64 (not on baseline x86-64), which moved a few
# precomputed displacements by 1/16 px and made CPU frames differ between the architectures.
target_compile_options(talkface_core PRIVATE -ffp-contract=off)
target_compile_definitions(talkface_core PUBLIC EIGEN_NO_EXCEPTIONS=1)
set_target_properties(talkface_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
talkface_warnings(talkface_core)
