find_package(GTest REQUIRED)
include(GoogleTest)

# talkface_test(name SOURCES... [COST seconds] [LIBS ...]): one GoogleTest binary, its cases
# registered with CTest one by one so that the summary shows what ran. COST: about the longest
# case's seconds under ASan (the slowest build CI runs). CTest starts the costliest tests first
# when it has no timings of its own (a fresh clone), so that the long ones do not come last and
# leave one core idle: in the CI of stop 20 the sanitize tests took 512 s for 718 s of work on
# 2 cores.
function(talkface_test name)
  cmake_parse_arguments(T "" "COST" "LIBS" ${ARGN})
  if(NOT T_COST)
    set(T_COST 0)
  endif()
  add_executable(${name} ${T_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE GTest::gtest GTest::gtest_main ${T_LIBS})
  target_compile_definitions(${name} PRIVATE
    TALKFACE_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
    TALKFACE_BUILD_ASSETS_DIR="${PROJECT_BINARY_DIR}/assets")
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  talkface_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600 COST ${T_COST})
endfunction()

talkface_test(viseme_test core/viseme_test.cpp LIBS talkface::core)
talkface_test(lexicon_test core/lexicon_test.cpp LIBS talkface::core)
add_dependencies(lexicon_test talkface_lexicon)
talkface_test(timing_model_test core/timing_model_test.cpp LIBS talkface::core)
talkface_test(speech_rate_test core/speech_rate_test.cpp LIBS talkface::core)
add_dependencies(speech_rate_test talkface_lexicon)
talkface_test(y4m_writer_test platform/y4m_writer_test.cpp LIBS talkface::platform_video)
talkface_test(output_check_test platform/output_check_test.cpp LIBS talkface::platform_io)
talkface_test(headless_context_gl_test platform/headless_context_gl_test.cpp LIBS talkface::platform_gl)
talkface_test(egl_setup_gl_test platform/egl_setup_gl_test.cpp LIBS talkface::platform_gl)
talkface_test(letter_to_sound_test core/letter_to_sound_test.cpp LIBS talkface::core)
add_dependencies(letter_to_sound_test talkface_lts_assets)
talkface_test(text_normalizer_test core/text_normalizer_test.cpp LIBS talkface::core)
talkface_test(utf8_test core/utf8_test.cpp LIBS talkface::core)
# Speech (docs/speech.md): Flite's phone table, the pronunciation file, the voices, and the
# app's pipeline with Flite (the track timed by Flite's segments, chunks, pieces).
talkface_test(speech_test speech/flite_phones_test.cpp speech/pronunciation_file_test.cpp
  speech/flite_voice_test.cpp speech/wav_writer_test.cpp LIBS talkface::platform_speech)
talkface_test(speech_pipeline_test speech/speech_pipeline_test.cpp LIBS talkface::app_speech)
add_dependencies(speech_pipeline_test talkface_lexicon talkface_lts_assets)
# Offline sync: the default face's lips close within every p, b, m Flite says, in both modes.
talkface_test(lip_sync_test speech/lip_sync_test.cpp LIBS talkface::app_speech talkface::platform_render
  talkface::platform_face)
target_include_directories(lip_sync_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/platform)
add_dependencies(lip_sync_test talkface_lexicon talkface_lts_assets talkface_default_face)
# The warp engine (rbf_warp, face_mesh, fold_check, displacement_bank, frame_sampler,
# cpu_renderer) on the synthetic test face; one binary, since the face is drawn once per binary.
# frame_sampler_test.cpp replaces the global operator new with a counting one for the binary.
talkface_test(warp_test core/rbf_warp_test.cpp core/face_mesh_test.cpp core/fold_check_test.cpp
  core/displacement_bank_test.cpp core/frame_sampler_test.cpp core/cpu_renderer_test.cpp
  core/pass_spread_test.cpp core/test_face.cpp LIBS talkface::core)
# Faces: the loader's table of malformed faces and the generated default face, measured on pixels.
talkface_test(face_loader_test platform/face_loader_test.cpp COST 20 LIBS talkface::platform_face talkface::platform_io)
talkface_test(default_face_test platform/default_face_test.cpp COST 6 LIBS talkface::platform_face)
add_dependencies(face_loader_test talkface_default_face)
add_dependencies(default_face_test talkface_default_face)
# Co-articulation (docs/timing.md): the dominance model on tracks made by hand (the binary counts
# allocations), and measured on the default face's lip nodes over a table of sentences.
talkface_test(coarticulation_test core/coarticulation_test.cpp LIBS talkface::core)
# make-face's key picking: the clearest instance per class, the stillest frame, blinks.
talkface_test(key_picking_test core/key_picking_test.cpp LIBS talkface::core)
# Head motion (docs/motion.md): the generator on hand-made tracks; the head rig on the default face.
talkface_test(head_motion_test core/head_motion_test.cpp LIBS talkface::core)
talkface_test(head_rig_face_test platform/head_rig_face_test.cpp COST 12
  LIBS talkface::platform_render talkface::platform_face)
add_dependencies(head_rig_face_test talkface_default_face talkface_lexicon)
talkface_test(coarticulation_face_test platform/coarticulation_face_test.cpp
  LIBS talkface::platform_render talkface::platform_face)
add_dependencies(coarticulation_face_test talkface_default_face talkface_lexicon)
# Sound out: the sound's clock against a simulated device (ten minutes, no drift), and the
# ALSA output through the `file` plugin, so the real thread runs without a card.
talkface_test(sound_clock_test platform/sound_clock_test.cpp LIBS talkface::platform_audio)
talkface_test(alsa_output_test platform/alsa_output_test.cpp LIBS talkface::platform_audio)

# The talkface binary as tests start it (through a shell or execute_process). In a cross build
# that is a wrapper running it through CMAKE_CROSSCOMPILING_EMULATOR (qemu-user), which CTest
# adds only to commands that name a target; natively it is the binary itself.
if(CMAKE_CROSSCOMPILING AND CMAKE_CROSSCOMPILING_EMULATOR)
  string(REPLACE ";" " " _emulator "${CMAKE_CROSSCOMPILING_EMULATOR}")
  file(GENERATE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/talkface-emulated
       CONTENT "#!/bin/sh\nexec ${_emulator} '$<TARGET_FILE:talkface>' \"$@\"\n"
       FILE_PERMISSIONS OWNER_READ OWNER_WRITE OWNER_EXECUTE GROUP_READ GROUP_EXECUTE
                        WORLD_READ WORLD_EXECUTE)
  set(TALKFACE_TEST_BIN ${CMAKE_CURRENT_BINARY_DIR}/talkface-emulated)
else()
  set(TALKFACE_TEST_BIN $<TARGET_FILE:talkface>)
endif()

# Golden outputs of the command line: tests/cli/golden/NAME.out holds what the command prints.
function(talkface_cli_golden name)
  cmake_parse_arguments(G "" "STDIN;EXIT;STDERR" "ARGS" ${ARGN})
  set(extra "")
  if(G_STDIN)
    list(APPEND extra -DSTDIN=${CMAKE_CURRENT_SOURCE_DIR}/cli/${G_STDIN})
  endif()
  if(DEFINED G_EXIT)
    list(APPEND extra -DEXPECT_EXIT=${G_EXIT})
  endif()
  if(DEFINED G_STDERR)
    list(APPEND extra "-DSTDERR_MATCH=${G_STDERR}")
  endif()
  string(REPLACE ";" "|" args "${G_ARGS}")  # lists cannot cross -D; run_golden splits at |
  add_test(NAME cli_${name}
           COMMAND ${CMAKE_COMMAND} -DTALKFACE=${TALKFACE_TEST_BIN} "-DARGS=${args}"
                   -DGOLDEN=${CMAKE_CURRENT_SOURCE_DIR}/cli/golden/${name}.out ${extra}
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_golden.cmake)
endfunction()
talkface_cli_golden(phonemes_sources ARGS phonemes --speech none "Dr. Smith paid $5 for 21st-century NASA tech at the café, XYZ! Blorptastic zorgle.")
talkface_cli_golden(phonemes_stdin ARGS phonemes --speech none - STDIN stdin.txt)
talkface_cli_golden(track_json ARGS track --speech none "Hello, world. Don't stop!")
talkface_cli_golden(track_tsv_slow ARGS track --speech none --format tsv --wpm 120 "I'm at 10% of 1,999 o'clock.")
talkface_cli_golden(track_empty ARGS track --speech none - STDIN empty.txt)  # CMake drops an empty argument; stdin carries it
talkface_cli_golden(track_punctuation_only ARGS track --speech none "?!... ,,;")
talkface_cli_golden(track_bad_format ARGS track --format xml hello EXIT 2)
talkface_cli_golden(unknown_command ARGS frobnicate EXIT 2 STDERR "'frobnicate' is not a command")
# The voice (docs/speech.md): Flite's lexicon, talkface's letter-to-sound and spelling, each
# word's source; the track timed by Flite's segments; an unknown voice is a usage error.
talkface_cli_golden(phonemes_flite ARGS phonemes "Dr. Smith paid $5 for NASA tech, XYZ! Blorptastic zorgle.")
talkface_cli_golden(track_flite_tsv ARGS track --format tsv "Hello, world. Don't stop!")
talkface_cli_golden(track_unknown_voice ARGS track --voice robot hello EXIT 2
                    STDERR "unknown voice 'robot' \\(built-in voices: slt, awb, rms, kal16; or a path to a .flitevox file\\)")
talkface_cli_golden(track_bad_voice_file ARGS track --voice ${CMAKE_CURRENT_SOURCE_DIR}/cli/empty.txt hello
                    EXIT 3 STDERR "voice .*/cli/empty.txt: not a Flite voice file that loads")
# Bad data: a missing lexicon and a corrupt one name the file and the reason, exit 3.
file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli-data/missing ${CMAKE_CURRENT_BINARY_DIR}/cli-data/corrupt)
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/cli-data/corrupt/lexicon.bin "TFLX not really a lexicon")
talkface_cli_golden(missing_lexicon ARGS track --data-dir ${CMAKE_CURRENT_BINARY_DIR}/cli-data/missing hi
                    EXIT 3 STDERR "lexicon: .*/missing/lexicon.bin: cannot open: No such file or directory")
talkface_cli_golden(corrupt_lexicon ARGS phonemes --data-dir ${CMAKE_CURRENT_BINARY_DIR}/cli-data/corrupt hi
                    EXIT 3 STDERR "lexicon: .*/corrupt/lexicon.bin: corrupt lexicon: ")
# The same for lts.bin, beside a good lexicon: missing, truncated, not a model, and a model of the
# version before the mapped layout (an old install's data folder). The damaged copies are cut
# from the built model when the tests run (a fixture), since CMake cannot write binary files.
set(_lts_cli ${CMAKE_CURRENT_BINARY_DIR}/cli-data/lts)
set(_assets ${PROJECT_BINARY_DIR}/assets)
add_test(NAME cli_lts_data_setup COMMAND sh -c "set -e
  for k in missing truncated magic version flipped; do
    mkdir -p ${_lts_cli}/$k && ln -sf ${_assets}/lexicon.bin ${_lts_cli}/$k/lexicon.bin; done
  rm -f ${_lts_cli}/missing/lts.bin
  head -c 100000 ${_assets}/lts.bin > ${_lts_cli}/truncated/lts.bin
  { printf XFLTSMDL; tail -c +9 ${_assets}/lts.bin; } > ${_lts_cli}/magic/lts.bin
  { head -c 8 ${_assets}/lts.bin; printf '\\001\\000\\000\\000'; tail -c +13 ${_assets}/lts.bin; } > ${_lts_cli}/version/lts.bin
  { head -c 9000000 ${_assets}/lts.bin; printf XXXXXXXX; tail -c +9000009 ${_assets}/lts.bin; } > ${_lts_cli}/flipped/lts.bin
  ! cmp -s ${_assets}/lts.bin ${_lts_cli}/flipped/lts.bin")
set_tests_properties(cli_lts_data_setup PROPERTIES FIXTURES_SETUP lts_cli_data)
talkface_cli_golden(missing_lts ARGS phonemes --data-dir ${_lts_cli}/missing hi EXIT 3
                    STDERR "letter-to-sound model: .*/missing/lts.bin: cannot open: No such file or directory")
talkface_cli_golden(truncated_lts ARGS phonemes --data-dir ${_lts_cli}/truncated hi EXIT 3
                    STDERR "letter-to-sound model: .*/truncated/lts.bin: size 100000 does not match its header")
talkface_cli_golden(corrupt_lts ARGS phonemes --data-dir ${_lts_cli}/magic hi EXIT 3
                    STDERR "letter-to-sound model: .*/magic/lts.bin: bad magic \\(not a letter-to-sound model\\)")
talkface_cli_golden(old_version_lts ARGS track --data-dir ${_lts_cli}/version hi EXIT 3
                    STDERR "letter-to-sound model: .*/version/lts.bin: unsupported version 1, expected 2")
# Eight bytes overwritten inside the trie: loading reads only the header and small tables, so a
# one-shot command runs (the search stays inside the file); the kiosk verifies at start and
# refuses it (docs/letter-to-sound.md).
talkface_cli_golden(flipped_lts_phonemes ARGS phonemes --speech none --data-dir ${_lts_cli}/flipped hello)
talkface_cli_golden(flipped_lts_run ARGS run --display headless --data-dir ${_lts_cli}/flipped EXIT 3
                    STDERR "letter-to-sound model: .*/flipped/lts.bin: checksum mismatch")
set_tests_properties(cli_missing_lts cli_truncated_lts cli_corrupt_lts cli_old_version_lts
                     cli_flipped_lts_phonemes cli_flipped_lts_run PROPERTIES FIXTURES_REQUIRED lts_cli_data)
# Text over --max-chars is cut at a word boundary, and the cut is said on stderr.
talkface_cli_golden(phonemes_truncated ARGS phonemes --speech none --max-chars 20 "one two three four five six seven"
                    STDERR "text of 33 characters cut at a word boundary before 20")
# GLES2 renderer on headless EGL (llvmpipe in CI): against the key images, the CPU reference
# renderer, and for leaks.
talkface_test(gles2_renderer_gl_test platform/gles2_renderer_gl_test.cpp COST 10 LIBS talkface::platform_render)
talkface_test(gl_vs_cpu_gl_test platform/gl_vs_cpu_gl_test.cpp LIBS talkface::platform_render talkface::platform_face)
add_dependencies(gl_vs_cpu_gl_test talkface_default_face)
talkface_test(one_pass_gl_test platform/one_pass_gl_test.cpp COST 25 LIBS talkface::platform_render talkface::platform_face)
add_dependencies(one_pass_gl_test talkface_default_face talkface_lexicon)
# Motion 0 draws the frames drawn without the head transform, on both renderers (docs/motion.md).
talkface_test(motion_zero_gl_test platform/motion_zero_gl_test.cpp COST 15
  LIBS talkface::platform_render talkface::platform_face)
add_dependencies(motion_zero_gl_test talkface_default_face talkface_lexicon)
talkface_test(app_config_test app/app_config_test.cpp LIBS talkface::app_logic)
talkface_test(kiosk_state_test app/kiosk_state_test.cpp LIBS talkface::app_logic)
talkface_test(kiosk_state_utterances_test app/kiosk_state_utterances_test.cpp LIBS talkface::app_logic)
talkface_test(kiosk_state_growing_test app/kiosk_state_growing_test.cpp LIBS talkface::app_logic)
talkface_test(frame_size_test app/frame_size_test.cpp LIBS talkface::app_logic)
# `talkface render` end to end: a sentence to Y4M, parsed back; determinism; exit codes.
find_package(nlohmann_json 3 REQUIRED)
talkface_test(render_cli_gl_test platform/render_cli_gl_test.cpp COST 25
  LIBS talkface::platform_render talkface::platform_face talkface::platform_video nlohmann_json::nlohmann_json)
target_compile_definitions(render_cli_gl_test PRIVATE TALKFACE_BIN="${TALKFACE_TEST_BIN}")
add_dependencies(render_cli_gl_test talkface talkface_default_face)
# `talkface check-face` end to end on edited copies of the default face: contact sheets of a
# sound face and of one that only folds; none for a face out of order.
talkface_test(check_face_cli_test app/check_face_cli_test.cpp COST 10 LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(check_face_cli_test PRIVATE TALKFACE_BIN="${TALKFACE_TEST_BIN}")
add_dependencies(check_face_cli_test talkface talkface_default_face)
# `render --points` (platform/render/frame_points): the true feature points of every frame, in
# process on the default face and end to end through the binary (CPU renderer).
talkface_test(frame_points_test platform/frame_points_test.cpp
  LIBS talkface::platform_render talkface::platform_face)
add_dependencies(frame_points_test talkface_default_face talkface_lexicon)
talkface_test(render_points_cli_test platform/render_points_cli_test.cpp COST 15
  LIBS talkface::platform_render talkface::platform_face talkface::platform_video)
target_compile_definitions(render_points_cli_test PRIVATE TALKFACE_BIN="${TALKFACE_TEST_BIN}")
add_dependencies(render_points_cli_test talkface talkface_default_face)
# The output container of `render --out` (pure, every configuration); with the encoder built,
# `render --out F.mp4|F.mkv` decoded back with FFmpeg against the Y4M of the same render, and
# failed encodes leaving nothing; without it, the binary's refusal of an .mp4 (exit 5).
talkface_test(video_container_test platform/video_container_test.cpp LIBS talkface::platform_video)
if(TARGET talkface::platform_encode)
  talkface_test(encode_test platform/encode_test.cpp COST 40
    LIBS talkface::platform_encode talkface::platform_video PkgConfig::TALKFACE_FFMPEG)
  target_compile_definitions(encode_test PRIVATE TALKFACE_BIN="${TALKFACE_TEST_BIN}")
  add_dependencies(encode_test talkface talkface_default_face)
else()
  add_test(NAME render_without_encoder_refuses_mp4
    COMMAND sh -c "\"$0\" render --text hi --out \"$1\" 2>&1; echo \"exit $?\"; if test -e \"$1\"; then echo left a file; fi"
            ${TALKFACE_TEST_BIN} ${CMAKE_CURRENT_BINARY_DIR}/no-encoder.mp4)
  set_tests_properties(render_without_encoder_refuses_mp4 PROPERTIES
    PASS_REGULAR_EXPRESSION "built without the video encoder.*--out [^ ]*/no-encoder[.]y4m.*exit 5"
    FAIL_REGULAR_EXPRESSION "left a file")
endif()
# make-face's alignment (TALKFACE_MAKE_FACE): MFCCs, banded DTW and the time map on made-up
# sequences; then on Flite's slt against rms at 140 wpm, phone boundaries against rms's own.
if(TARGET talkface::platform_align)
  talkface_test(align_test align/mfcc_test.cpp align/banded_dtw_test.cpp LIBS talkface::platform_align)
  talkface_test(flite_alignment_test align/flite_alignment_test.cpp COST 10
    LIBS talkface::platform_align talkface::app_speech)
  add_dependencies(flite_alignment_test talkface_lexicon talkface_lts_assets)
endif()
# make-face's decoding (platform/decode): MediaEncoder's MP4 and MKV with sound read back, and
# the test's own variable-frame-rate and rotated files; every error's message.
if(TARGET talkface::platform_decode AND TARGET talkface::platform_encode)
  talkface_test(media_decoder_test decode/media_decoder_test.cpp decode/h264_writer.cpp COST 5
    LIBS talkface::platform_decode talkface::platform_encode talkface::platform_speech
    PkgConfig::TALKFACE_DECODE_FFMPEG)
endif()
# make-face's tracking (platform/track): a textured image moved by known sub-pixel motions;
# the spool of frames tracked backwards.
if(TARGET talkface::platform_track)
  talkface_test(point_tracker_test track/point_tracker_test.cpp LIBS talkface::platform_track)
  # The lower lip's sides found on the default face's keys (docs/make-face.md, The lower lip's
  # sides looked for).
  talkface_test(lip_sides_test track/lip_sides_test.cpp
    LIBS talkface::platform_track talkface::platform_face)
  add_dependencies(lip_sides_test talkface_default_face)
  talkface_test(gray_spool_test track/gray_spool_test.cpp LIBS talkface::platform_track)
endif()
# talkface make-face end to end (docs/make-face.md): the round trip on the default face (still,
# then with head motion at a low bit rate), the bad inputs, --still, exit 6 for a failing face.
if(TARGET talkface::platform_makeface)
  talkface_test(key_image_test makeface/key_image_test.cpp
    LIBS talkface::platform_makeface talkface::platform_face)
  add_dependencies(key_image_test talkface_default_face)
  talkface_test(label_points_test makeface/label_points_test.cpp
    LIBS talkface::platform_makeface talkface::platform_face)
endif()
if(TARGET talkface::platform_makeface AND TARGET talkface::platform_encode)
  talkface_test(make_face_cli_test makeface/make_face_cli_test.cpp COST 240
    LIBS talkface::platform_face talkface::platform_video)
  target_compile_definitions(make_face_cli_test PRIVATE TALKFACE_BIN="${TALKFACE_TEST_BIN}")
  add_dependencies(make_face_cli_test talkface talkface_default_face)
endif()
talkface_test(caption_test platform/caption_test.cpp LIBS talkface::platform_caption)
# KMS display: mode requests and choice, the flip clock (pure); open's errors with no display.
talkface_test(kms_mode_test platform/kms_mode_test.cpp platform/flip_clock_test.cpp LIBS talkface::platform_kms)
talkface_test(kms_display_test platform/kms_display_test.cpp LIBS talkface::platform_kms)
talkface_test(stop_signal_guard_test platform/stop_signal_guard_test.cpp LIBS talkface::platform_io)
# kms_smoke: the display on a real device (vkms in the virtual board), figures printed; not a
# CTest case, since CI's container has no DRM device.
add_executable(kms_smoke platform/kms_smoke.cpp)
target_link_libraries(kms_smoke PRIVATE talkface::platform_kms)
talkface_warnings(kms_smoke)

# Input (platform/input): descriptors and report streams, layouts, repeat and debounce tables
# (pure); the device layer failing cleanly with no /dev/hidraw* or /dev/gpiochip*; InputHub.
talkface_test(input_test platform/hid_report_descriptor_test.cpp platform/keyboard_layout_test.cpp
  platform/key_repeat_test.cpp platform/button_debouncer_test.cpp platform/input_hub_test.cpp
  LIBS talkface::platform_input)
# end input tests
# The service manager's side: sd_notify messages to a socket standing in for systemd's.
talkface_test(service_notifier_test platform/service_notifier_test.cpp LIBS talkface::platform_service)
# `talkface run` headless end to end: a scripted kiosk session to Y4M, checked on pixels.
talkface_test(run_cli_gl_test app/run_cli_gl_test.cpp COST 6 LIBS talkface::platform_video)
target_compile_definitions(run_cli_gl_test PRIVATE TALKFACE_BIN="${TALKFACE_TEST_BIN}")
add_dependencies(run_cli_gl_test talkface talkface_default_face)
# The kiosk's sound through ALSA's file plugin: recorded samples, lips and a missing device.
talkface_test(run_audio_cli_test app/run_audio_cli_test.cpp COST 30
  LIBS talkface::platform_video talkface::app_speech)
target_compile_definitions(run_audio_cli_test PRIVATE TALKFACE_BIN="${TALKFACE_TEST_BIN}")
add_dependencies(run_audio_cli_test talkface talkface_default_face talkface_lts_assets)
# The control socket's live set of voice, wpm and volume: recorded samples per utterance.
talkface_test(run_set_cli_test app/run_set_cli_test.cpp COST 35
  LIBS talkface::app_speech nlohmann_json::nlohmann_json)
target_compile_definitions(run_set_cli_test PRIVATE TALKFACE_BIN="${TALKFACE_TEST_BIN}")
add_dependencies(run_set_cli_test talkface talkface_default_face talkface_lts_assets)
# Faults through the binary (docs/reliability.md): bad data exits 3, missing devices run on,
# unplug keeps the text, SIGTERM exits 0 with the video closed, a key flood neither crashes nor stalls.
talkface_test(faults_test app/faults_test.cpp COST 15 LIBS talkface::platform_video)
target_compile_definitions(faults_test PRIVATE TALKFACE_BIN="${TALKFACE_TEST_BIN}")
add_dependencies(faults_test talkface talkface_default_face talkface_lts_assets)
# The control socket: the line protocol's table of errors and the server on a real socket.
talkface_test(control_protocol_test platform/control_protocol_test.cpp LIBS talkface::platform_control)
talkface_test(control_server_test platform/control_server_test.cpp LIBS talkface::platform_control)
# The kiosk's systemd unit as systemd reads it (Type=notify, the watchdog): no message at all.
find_program(TALKFACE_SYSTEMD_ANALYZE systemd-analyze DOC "systemd-analyze (Debian package systemd)" REQUIRED)
add_test(NAME packaging_unit_verify
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/packaging/verify_unit.sh ${PROJECT_SOURCE_DIR}/packaging/talkface.service
          $<TARGET_FILE:talkface>)
# A headless kiosk driven by 8 clients sending 1,000 mixed requests through its control socket:
# no crash, every utterance ends exactly once, no descriptor leaked (docs/control.md).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
# The interpreter by its path, not the imported target: a cross build's emulator is put in front of
# a target (qemu-aarch64 running the host's python), never in front of a path.
add_test(NAME control_load
  COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/control/control_load_test.py ${TALKFACE_TEST_BIN}
          ${CMAKE_CURRENT_BINARY_DIR}/control_load)
set_tests_properties(control_load PROPERTIES TIMEOUT 300 COST 120)
# examples/faq-agent against a headless kiosk with a scripted visitor (on_enter = send).
add_test(NAME faq_agent_example
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/control/faq_agent_test.sh ${TALKFACE_TEST_BIN}
          ${CMAKE_CURRENT_BINARY_DIR}/faq_agent)
set_tests_properties(faq_agent_example PROPERTIES TIMEOUT 300 COST 18)
# The unit's hardening as `systemd-analyze security` rates it: at most 3.0 (issue 16).
add_test(NAME packaging_unit_security
  COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/packaging/security_unit.sh ${PROJECT_SOURCE_DIR}/packaging/talkface.service
          $<TARGET_FILE:talkface> 3.0)
# The virtual board under qemu (label vboard, not in the default run): tests/vboard.
add_subdirectory(vboard)
