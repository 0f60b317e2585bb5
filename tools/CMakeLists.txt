# Build-time tools: they run on the build machine and turn Debian's data into talkface's own
# compact forms (lexicon, letter-to-sound model, default face). Not installed.

add_executable(talkface-lexicon-compile lexicon_compile/main.cpp)
target_link_libraries(talkface-lexicon-compile PRIVATE talkface::core)
talkface_warnings(talkface-lexicon-compile)
add_subdirectory(lts_train)
add_subdirectory(face_gen)
