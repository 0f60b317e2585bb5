# talkface::core — the method, in two halves that follow the data flow:
#   text/  text to timed visemes: normaliser, lexicon, letter-to-sound, phonemizer, timing, track
#   warp/  faces to frames: RBF warps, meshes, the displacement bank, the sampler, CPU renderer
# and what both share (include/talkface/core: Result, UTF-8, visemes, images).
# The standard library and Eigen only: no OS, GL or device headers; time is a parameter.
find_package(Eigen3 3.4 REQUIRED NO_MODULE)

add_library(talkface_core STATIC
  src/utf8.cpp
  src/viseme.cpp
  text/src/coarticulation.cpp
  text/src/head_motion.cpp
  text/src/key_picking.cpp
  text/src/cmudict_reader.cpp
  text/src/letter_to_sound.cpp
  text/src/lexicon.cpp
  text/src/number_words.cpp
  text/src/phoneme.cpp
  text/src/phonemizer.cpp
  text/src/text_normalizer.cpp
  text/src/text_normalizer_scanner.cpp
  text/src/text_normalizer_scanner_numbers.cpp
  text/src/text_normalizer_scanner_phone.cpp
  text/src/text_normalizer_scanner_roman.cpp
  text/src/timing_model.cpp
  text/src/track.cpp
  warp/src/cpu_renderer.cpp
  warp/src/displacement_bank.cpp
  warp/src/face_mesh.cpp
  warp/src/face_model.cpp
  warp/src/face_point_nodes.cpp
  warp/src/fold_check.cpp
  warp/src/frame_sampler.cpp
  warp/src/head_rig.cpp
  warp/src/head_ring_nodes.cpp
  warp/src/mouth_layout.cpp
  warp/src/pass_spread.cpp
  warp/src/rbf_warp.cpp
  warp/src/warp_layouts.cpp
  warp/src/warp_settings.cpp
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

# --- The core as a library for other projects: find_package(talkface) gives talkface::core,
# pkg-config gives talkface. Headers go to <prefix>/include/talkface/core/{,text/,warp/}; the
# archive to <libdir>. These rules are the `dev` component: the kiosk's Debian package installs
# the `runtime` component only (packaging/CMakeLists.txt), so boards get no headers.
if(TALKFACE_INSTALL_CORE)
  include(CMakePackageConfigHelpers)
  set_target_properties(talkface_core PROPERTIES EXPORT_NAME core)
  target_include_directories(talkface_core PUBLIC $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  install(TARGETS talkface_core EXPORT talkfaceTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} COMPONENT dev)
  install(DIRECTORY include/ text/include/ warp/include/
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} COMPONENT dev FILES_MATCHING PATTERN "*.hpp")
  set(_cmakedir ${CMAKE_INSTALL_LIBDIR}/cmake/talkface)
  install(EXPORT talkfaceTargets NAMESPACE talkface:: DESTINATION ${_cmakedir} COMPONENT dev)
  configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/talkfaceConfig.cmake.in
    ${CMAKE_CURRENT_BINARY_DIR}/talkfaceConfig.cmake INSTALL_DESTINATION ${_cmakedir})
  # 0.x: the API may still change between minor versions, so only the same minor matches.
  write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/talkfaceConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/talkfaceConfig.cmake
                ${CMAKE_CURRENT_BINARY_DIR}/talkfaceConfigVersion.cmake
          DESTINATION ${_cmakedir} COMPONENT dev)
  # The .pc finds its prefix from where it lies, so `cmake --install --prefix DIR` works too.
  file(RELATIVE_PATH _pc_to_prefix /${CMAKE_INSTALL_LIBDIR}/pkgconfig /)
  string(REGEX REPLACE "/$" "" _pc_to_prefix "${_pc_to_prefix}")
  configure_file(${PROJECT_SOURCE_DIR}/cmake/talkface.pc.in ${CMAKE_CURRENT_BINARY_DIR}/talkface.pc
                 @ONLY)
  install(FILES ${CMAKE_CURRENT_BINARY_DIR}/talkface.pc
          DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig COMPONENT dev)
endif()
