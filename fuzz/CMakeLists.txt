# libFuzzer targets (TALKFACE_FUZZ=ON, clang): one per parser of outside input, each calling the
# project's own parsing API. The top-level CMakeLists.txt instruments the whole build with
# -fsanitize=fuzzer-no-link,address,undefined when TALKFACE_FUZZ is on; scripts/fuzz.sh builds
# and runs them. Seed corpora: fuzz/corpus/<target>/ (small files made for this, committed).

# talkface_fuzzer(name source LIBS ...): a libFuzzer binary named <name>_fuzz.
function(talkface_fuzzer name source)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzz ${source})
  target_link_libraries(${name}_fuzz PRIVATE ${F_LIBS})
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  target_include_directories(${name}_fuzz PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  talkface_warnings(${name}_fuzz)
  add_dependencies(talkface_fuzzers ${name}_fuzz)
endfunction()

add_custom_target(talkface_fuzzers)
talkface_fuzzer(text_phonemize text_phonemize_fuzz.cpp LIBS talkface::core)
talkface_fuzzer(lexicon lexicon_fuzz.cpp LIBS talkface::core)
talkface_fuzzer(lts lts_fuzz.cpp LIBS talkface::core)
talkface_fuzzer(face_manifest face_manifest_fuzz.cpp LIBS talkface::platform_face)
talkface_fuzzer(labelme labelme_fuzz.cpp LIBS talkface::platform_face)
talkface_fuzzer(image_decode image_decode_fuzz.cpp LIBS talkface::platform_face)
talkface_fuzzer(hid_report hid_report_fuzz.cpp LIBS talkface::platform_input)
talkface_fuzzer(config config_fuzz.cpp LIBS talkface::app_logic)
talkface_fuzzer(input_script input_script_fuzz.cpp LIBS talkface::platform_input)
talkface_fuzzer(control_line control_line_fuzz.cpp LIBS talkface::platform_control)
talkface_fuzzer(flite_phones flite_phones_fuzz.cpp LIBS talkface::platform_speech)
talkface_fuzzer(pronunciations pronunciations_fuzz.cpp LIBS talkface::platform_speech)
