# The one binary, `talkface`, with git-style subcommands.
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)

add_executable(talkface
  cmd_phonemes.cpp
  cmd_track.cpp
  data_paths.cpp
  main.cpp
  speech_pipeline.cpp
  text_input.cpp
)
target_link_libraries(talkface PRIVATE talkface::core talkface::platform_io CLI11::CLI11 nlohmann_json::nlohmann_json)
target_compile_definitions(talkface PRIVATE
  TALKFACE_VERSION="${PROJECT_VERSION}"
  TALKFACE_INSTALL_DATADIR="${CMAKE_INSTALL_FULL_DATADIR}/talkface")
talkface_warnings(talkface)
install(TARGETS talkface RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# Run from the build tree, the binary finds its data in <build>/assets: make it first.
add_dependencies(talkface talkface_lexicon talkface_lts_assets)
