# The one binary, `talkface`, with git-style subcommands.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(talkface
  cmd_check_face.cpp
  cmd_control_client.cpp
  cmd_make_face.cpp
  cmd_phonemes.cpp
  cmd_render.cpp
  cmd_run.cpp
  cmd_track.cpp
  control_commands.cpp
  control_kiosk.cpp
  data_paths.cpp
  frame_dump.cpp
  face_setup.cpp
  kiosk.cpp
  kiosk_backend_headless.cpp
  kiosk_backend_kms.cpp
  kiosk_motion.cpp
  kiosk_voice.cpp
  main.cpp
  sheet_label.cpp
  text_input.cpp
  video_output.cpp
)
target_link_libraries(talkface PRIVATE talkface::core talkface::platform_io CLI11::CLI11 nlohmann_json::nlohmann_json)

# Text to track and voice, as every subcommand and the benchmarks do it: the data files, the
# engine (Flite or none), the user's pronunciations (docs/speech.md).
add_library(talkface_app_speech STATIC speech_pipeline.cpp speech_pipeline_flite.cpp)
add_library(talkface::app_speech ALIAS talkface_app_speech)
target_include_directories(talkface_app_speech PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_app_speech PUBLIC talkface::core talkface::platform_io
  talkface::platform_speech)
talkface_warnings(talkface_app_speech)
target_link_libraries(talkface PRIVATE talkface::app_speech)
# Each definition on the files that read it, so that the rest compile alike in every build
# folder, install prefix and encoder setting (ccache serves the pkg build from the release one).
set_property(SOURCE main.cpp control_commands.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  TALKFACE_VERSION="${PROJECT_VERSION}")
set_property(SOURCE data_paths.cpp APPEND PROPERTY COMPILE_DEFINITIONS
  TALKFACE_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/talkface")
talkface_warnings(talkface)
install(TARGETS talkface RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Run from the build tree, the binary finds its data in <build>/assets: make it first.
add_dependencies(talkface talkface_lexicon talkface_lts_assets)
# talkface render: headless GLES2 (or CPU) frames of a face to Y4M/PNG.
target_link_libraries(talkface PRIVATE talkface::platform_render talkface::platform_video talkface::platform_face)
add_dependencies(talkface talkface_default_face)
# render --out F.mp4|F.mkv: the encoder, where the build has it (TALKFACE_ENCODER; without it
# render says so and suggests .y4m).
if(TARGET talkface::platform_encode)
  target_link_libraries(talkface PRIVATE talkface::platform_encode)
  set_property(SOURCE video_output.cpp APPEND PROPERTY COMPILE_DEFINITIONS TALKFACE_HAS_ENCODER=1)
endif()
# make-face: where its parts are built (TALKFACE_MAKE_FACE; without them it says what to install).
if(TARGET talkface::platform_makeface)
  target_sources(talkface PRIVATE make_face_alignment.cpp make_face_job.cpp)
  target_link_libraries(talkface PRIVATE talkface::platform_makeface)
  set_property(SOURCE cmd_make_face.cpp APPEND PROPERTY COMPILE_DEFINITIONS TALKFACE_HAS_MAKE_FACE=1)
endif()

# The kiosk's pure logic (config, state machine) as a library of its own, so that tests link it
# without the devices.
find_package(PkgConfig REQUIRED)
pkg_check_modules(TALKFACE_INIH REQUIRED IMPORTED_TARGET inih)
add_library(talkface_app_logic STATIC app_config.cpp frame_size.cpp kiosk_state.cpp
            kiosk_state_utterances.cpp)
add_library(talkface::app_logic ALIAS talkface_app_logic)
target_include_directories(talkface_app_logic PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(talkface_app_logic PUBLIC talkface::core PkgConfig::TALKFACE_INIH)
target_include_directories(talkface_app_logic PUBLIC ${PROJECT_SOURCE_DIR}/platform)
talkface_warnings(talkface_app_logic)
target_link_libraries(talkface PRIVATE talkface::app_logic)
# talkface run: the kiosk (KMS display, input hub, captions).
target_link_libraries(talkface PRIVATE talkface::platform_kms talkface::platform_input talkface::platform_caption
  talkface::platform_service)
# The control socket for agents (control_kiosk, control_commands; docs/control.md).
target_link_libraries(talkface PRIVATE talkface::platform_control)
# The voice out: ALSA from its own thread, the synthesis worker (kiosk_voice).
target_link_libraries(talkface PRIVATE talkface::platform_audio)
