# Generated assets: build outputs, never committed.

set(TALKFACE_ASSETS_DIR ${PROJECT_BINARY_DIR}/assets CACHE INTERNAL "where generated assets go")
file(MAKE_DIRECTORY ${TALKFACE_ASSETS_DIR})

# Lexicon: Debian's CMUdict compiled into talkface's binary form.
talkface_host_tool(lexicon_compile talkface-lexicon-compile)
add_custom_command(
  OUTPUT ${TALKFACE_ASSETS_DIR}/lexicon.bin
  COMMAND ${lexicon_compile} ${TALKFACE_CMUDICT} ${TALKFACE_ASSETS_DIR}/lexicon.bin
  DEPENDS ${TALKFACE_CMUDICT} talkface-lexicon-compile
  COMMENT "Compiling the pronunciation lexicon from ${TALKFACE_CMUDICT}"
  VERBATIM)
add_custom_target(talkface_lexicon ALL DEPENDS ${TALKFACE_ASSETS_DIR}/lexicon.bin)
install(FILES ${TALKFACE_ASSETS_DIR}/lexicon.bin DESTINATION ${CMAKE_INSTALL_DATADIR}/talkface)

# Letter-to-sound model (tools/lts_train, docs/letter-to-sound.md): lts.bin is trained on every
# word and shipped; lts-eval.bin leaves out the fixed 5% held-out split, written to
# lts-heldout.txt, for the accuracy test.
talkface_host_tool(lts_train talkface-lts-train)
add_custom_command(
  OUTPUT ${TALKFACE_ASSETS_DIR}/lts.bin
  COMMAND ${lts_train} --dict ${TALKFACE_CMUDICT} --out ${TALKFACE_ASSETS_DIR}/lts.bin
  DEPENDS ${TALKFACE_CMUDICT} talkface-lts-train
  COMMENT "Training the letter-to-sound model from ${TALKFACE_CMUDICT}"
  VERBATIM)
add_custom_command(
  OUTPUT ${TALKFACE_ASSETS_DIR}/lts-eval.bin ${TALKFACE_ASSETS_DIR}/lts-heldout.txt
  COMMAND ${lts_train} --dict ${TALKFACE_CMUDICT} --out ${TALKFACE_ASSETS_DIR}/lts-eval.bin
          --exclude-heldout --heldout-out ${TALKFACE_ASSETS_DIR}/lts-heldout.txt
  DEPENDS ${TALKFACE_CMUDICT} talkface-lts-train
  COMMENT "Training the held-out evaluation letter-to-sound model"
  VERBATIM)
add_custom_target(talkface_lts_assets ALL DEPENDS ${TALKFACE_ASSETS_DIR}/lts.bin
                  ${TALKFACE_ASSETS_DIR}/lts-eval.bin ${TALKFACE_ASSETS_DIR}/lts-heldout.txt)
install(FILES ${TALKFACE_ASSETS_DIR}/lts.bin DESTINATION ${CMAKE_INSTALL_DATADIR}/talkface)

# Default face (tools/face_gen, docs/face-format.md): 26 viseme keys and blink, with face.json.
set(TALKFACE_DEFAULT_FACE_DIR ${TALKFACE_ASSETS_DIR}/faces/default)
talkface_host_tool(face_gen talkface-face-gen)
add_custom_command(
  OUTPUT ${TALKFACE_DEFAULT_FACE_DIR}/face.json
  COMMAND ${face_gen} ${TALKFACE_DEFAULT_FACE_DIR}
  DEPENDS talkface-face-gen
  COMMENT "Generating the default face"
  VERBATIM)
add_custom_target(talkface_default_face ALL DEPENDS ${TALKFACE_DEFAULT_FACE_DIR}/face.json)
install(DIRECTORY ${TALKFACE_DEFAULT_FACE_DIR}/ DESTINATION ${CMAKE_INSTALL_DATADIR}/talkface/faces/default
        FILES_MATCHING PATTERN "*.json" PATTERN "*.png")

# make-face's script (docs/make-face.md): the words a speaker reads to the camera, every viseme
# class several times. A source file, copied beside the other data so the build tree and an
# install find it the same way.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/make-face-script.txt ${TALKFACE_ASSETS_DIR}/make-face-script.txt COPYONLY)
install(FILES ${TALKFACE_ASSETS_DIR}/make-face-script.txt DESTINATION ${CMAKE_INSTALL_DATADIR}/talkface)
