# talkface-lts-train: CMUdict -> letter-to-sound model (graphone n-gram, see
# docs/letter-to-sound.md). A host tool: exceptions and files are fine here.
find_package(Threads REQUIRED)
add_executable(talkface-lts-train
  main.cpp
  dictionary.cpp
  graphone_aligner.cpp
  kneser_ney.cpp
  model_writer.cpp
)
target_link_libraries(talkface-lts-train PRIVATE talkface::core Threads::Threads)
talkface_warnings(talkface-lts-train)
