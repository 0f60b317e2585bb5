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
