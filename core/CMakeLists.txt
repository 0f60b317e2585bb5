# talkface::core — the method: text to visemes, timing, RBF warps, frame sampling.
# The standard library and Eigen only: no OS, GL or device headers; time is a parameter.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(talkface_core STATIC
  src/cmudict_reader.cpp
  src/cpu_renderer.cpp
  src/displacement_bank.cpp
  src/face_mesh.cpp
  src/face_model.cpp
  src/face_point_nodes.cpp
  src/fold_check.cpp
  src/frame_sampler.cpp
  src/letter_to_sound.cpp
  src/lexicon.cpp
  src/mouth_layout.cpp
  src/number_words.cpp
  src/phoneme.cpp
  src/phonemizer.cpp
  src/rbf_warp.cpp
  src/text_normalizer.cpp
  src/text_normalizer_scanner.cpp
  src/timing_model.cpp
  src/track.cpp
  src/utf8.cpp
  src/viseme.cpp
  src/warp_metrics.cpp
)
add_library(talkface::core ALIAS talkface_core)
target_include_directories(talkface_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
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
