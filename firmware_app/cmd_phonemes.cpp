// talkface phonemes TEXT: one line a word: the word, its phonemes, and where they came from.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "commands.hpp"
#include "exit_codes.hpp"
#include "text_input.hpp"

namespace talkface::app {

int cmd_phonemes(int argc, char** argv) {
  CLI::App app{
      "Print the phonemes of each word of TEXT: word, phonemes, source (flite-lexicon, dict, lts, "
      "spelled or user)",
      "talkface phonemes"};
  TextInput in;
  in.add_to(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? kExitOk : kExitUsage;
  }
  int code = kExitOk;
  const auto spoken = in.speak("talkface phonemes", code);
  if (!spoken) return code;
  for (const auto& w : spoken->utterance.words) {
    std::printf("%s\t", w.text.c_str());
    for (std::size_t i = 0; i < w.phonemes.size(); ++i)
      std::printf("%s%.*s", i ? " " : "", int(core::phoneme_name(w.phonemes[i]).size()),
                  core::phoneme_name(w.phonemes[i]).data());
    std::printf("\t%.*s\n", int(core::source_name(w.source).size()),
                core::source_name(w.source).data());
  }
  return kExitOk;
}

}  // namespace talkface::app
